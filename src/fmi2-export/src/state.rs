//! Byte encoding of FMU states: little-endian, versioned and self-describing, so a
//! state serialized by one process can be checked and restored by another.
//!
//! Layout: magic `FMI2STAT`, format version (u32), total size (u64), the GUID
//! (length-prefixed UTF-8), then the payload written by the layer and the model,
//! then the [`checksum`] (u64) of all the bytes before it.

/// Increment when the layout of the payload changes. Version 2 added the checksum;
/// version 3 replaced the one "outputs current" flag by the stale output groups
/// (u64), and its values carry the tunable parameters as tuned.
pub const FORMAT_VERSION: u32 = 3;
pub const MAGIC: &[u8; 8] = b"FMI2STAT";

/// FNV-1a (64 bit) of `data`: the last 8 bytes of a serialized state. Each byte
/// step is a bijection of the running hash, so any change confined to one byte
/// (every single bit flip among them) changes the checksum: a damaged state that
/// would still parse (a flipped bit in a float) is refused instead of restored.
pub fn checksum(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Appends little-endian values to a byte buffer.
pub struct Writer<'a>(pub &'a mut Vec<u8>);

impl Writer<'_> {
    pub fn u8(&mut self, x: u8) {
        self.0.push(x);
    }
    pub fn u32(&mut self, x: u32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn i32(&mut self, x: i32) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.0.extend_from_slice(&x.to_bits().to_le_bytes());
    }
    pub fn bool(&mut self, x: bool) {
        self.u8(x as u8);
    }
    pub fn f64s(&mut self, xs: &[f64]) {
        for x in xs {
            self.f64(*x);
        }
    }
    pub fn bytes(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.0.extend_from_slice(b);
    }
}

/// Reads what [`Writer`] wrote; every read checks the remaining length.
pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Reader { data, pos: 0 }
    }
    pub fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if self.remaining() < n {
            return Err(format!(
                "truncated: {n} more bytes needed at offset {}, {} left",
                self.pos,
                self.remaining()
            ));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    pub fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn i32(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(
            self.take(4)?.try_into().expect("4 bytes"),
        ))
    }
    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn bool(&mut self) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            x => Err(format!(
                "invalid boolean byte {x} at offset {}",
                self.pos - 1
            )),
        }
    }
    pub fn f64_into(&mut self, out: &mut [f64]) -> Result<(), String> {
        for x in out {
            *x = self.f64()?;
        }
        Ok(())
    }
    pub fn bytes(&mut self) -> Result<&'a [u8], String> {
        let n = self.u64()?;
        let n = usize::try_from(n).map_err(|_| format!("length {n} too large"))?;
        self.take(n)
    }
    /// Fails unless everything was consumed.
    pub fn finish(&self) -> Result<(), String> {
        if self.remaining() != 0 {
            return Err(format!("{} unexpected trailing bytes", self.remaining()));
        }
        Ok(())
    }
}

/// The envelope of a serialized state, shared by the FMI 2.0 and FMI 3.0 layers (each
/// with its own magic and version): magic, format version, total size, the FMU's
/// identity (GUID or instantiation token), the payload, the checksum.
pub struct Envelope {
    pub magic: &'static [u8; 8],
    pub version: u32,
    /// What the identity is called in messages ("GUID", "instantiation token").
    pub identity_name: &'static str,
    /// What a state of this layer is called in messages ("FMU state").
    pub kind: &'static str,
}

/// A state whose envelope was checked; its checksum is verified by
/// [`Opened::verify`] once the payload has been parsed and checked (so that a damaged
/// value is named rather than only "checksum mismatch").
pub struct Opened<'a> {
    pub payload: Reader<'a>,
    body: &'a [u8],
    sum: u64,
}

impl Opened<'_> {
    pub fn verify(&self) -> Result<(), String> {
        if checksum(self.body) != self.sum {
            return Err(
                "checksum mismatch: the bytes were altered after they were serialized".into(),
            );
        }
        Ok(())
    }
}

impl Envelope {
    /// Wraps a payload written by the layer and the model.
    pub fn seal(&self, identity: &str, payload: &[u8]) -> Vec<u8> {
        let identity = identity.as_bytes();
        let total = self.magic.len() + 4 + 8 + 8 + identity.len() + payload.len() + 8;
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(self.magic);
        let mut w = Writer(&mut out);
        w.u32(self.version);
        w.u64(total as u64);
        w.bytes(identity);
        out.extend_from_slice(payload);
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        debug_assert_eq!(out.len(), total);
        out
    }

    /// Checks magic, version, size and identity; returns the payload to read.
    pub fn open<'a>(&self, data: &'a [u8], identity: &str) -> Result<Opened<'a>, String> {
        let magic = self.magic.len();
        if data.len() < magic || &data[..magic] != self.magic {
            return Err(format!(
                "not an {} of this exporter (bad magic bytes)",
                self.kind
            ));
        }
        let mut r = Reader::new(&data[magic..]);
        let version = r.u32()?;
        if version != self.version {
            return Err(format!(
                "state format version {version}, this FMU reads version {}",
                self.version
            ));
        }
        let total = r.u64()?;
        if total != data.len() as u64 {
            return Err(format!(
                "state header says {total} bytes, {} were given",
                data.len()
            ));
        }
        // The size is right: the last 8 bytes are the checksum.
        let header = magic + 4 + 8;
        if data.len() < header + 8 {
            return Err(format!("truncated: {} bytes hold no checksum", data.len()));
        }
        let (body, sum) = data.split_at(data.len() - 8);
        let mut payload = Reader::new(&body[header..]);
        let given = payload.bytes()?;
        if given != identity.as_bytes() {
            return Err(format!(
                "state belongs to the FMU with {} {}, not {identity}",
                self.identity_name,
                String::from_utf8_lossy(given),
            ));
        }
        Ok(Opened {
            payload,
            body,
            sum: u64::from_le_bytes(sum.try_into().expect("8 bytes")),
        })
    }
}

/// The FMI 2.0 layer's envelope.
pub const FMI2_ENVELOPE: Envelope = Envelope {
    magic: MAGIC,
    version: FORMAT_VERSION,
    identity_name: "GUID",
    kind: "FMU state",
};
