//! The envelope of a serialized FMU state, the same in both versions (each with its
//! own magic and format version), so a state serialized by one process can be
//! checked and restored by another.
//!
//! Layout: magic (8 bytes), format version (u32), total size (u64), the FMU's
//! identity (GUID or instantiation token, length-prefixed UTF-8), then the payload
//! written by the layer and the model, then the [`checksum`] (u64) of all the bytes
//! before it.

use fmi_model::state::{checksum, Reader, Writer};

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
