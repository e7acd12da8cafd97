//! The six FMU-state functions, the same in FMI 2.0 and FMI 3.0: get (a new state or
//! one given back, overwritten in place), set, free, size, serialize and deserialize,
//! with null, zeroed, foreign and damaged arguments.

use super::entropy::HUGE_COUNTS;
use super::mirror::Mirror;
use super::report::{Expect, Status, Violation, ERROR, OK, OK_OR_ERROR};
use super::session::{Comp, Session, Slot, Version};
use super::Entropy;
use std::ffi::c_void;
use std::ptr::{null, null_mut};

impl<V: Version> Session<'_, V> {
    /// A state pointer to pass: ours (index), null, the zeroed buffer, a foreign one.
    fn pick_state(&mut self, e: &mut impl Entropy) -> (Option<usize>, *mut c_void) {
        match if self.legal { 9 } else { e.below(10) } {
            0 => (None, null_mut()),
            1 => (None, self.zero_ptr()),
            2 if !self.foreign_state.is_null() => (None, self.foreign_state),
            _ if !self.states.is_empty() => {
                let k = e.below(self.states.len());
                (Some(k), self.states[k].ptr)
            }
            _ => (None, null_mut()),
        }
    }

    fn state_refused(&self, comp: Comp) -> bool {
        self.refused_unless(comp, Mirror::alive)
    }

    /// Records a state the FMU made (`own`: one of ours it overwrote in place).
    fn made_state(
        &mut self,
        function: &str,
        own: Option<usize>,
        before: *mut c_void,
        p: *mut c_void,
        m: Mirror<V::State>,
    ) -> Result<(), Violation> {
        match own {
            Some(k) => {
                if p != before {
                    return Err(self.violation(format!(
                        "{function} did not overwrite the state given back in place"
                    )));
                }
                self.states[k].m = m;
            }
            None => {
                if p.is_null() || p == before {
                    return Err(self.violation(format!("{function} made no new state ({p:?})")));
                }
                self.states.push(Slot { ptr: p, m });
            }
        }
        Ok(())
    }

    pub fn call_get_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let [function, ..] = V::FMU_STATE_FUNCTIONS;
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        // *FMUstate: null (a new state), one of ours (overwritten in place), the
        // zeroed buffer or a foreign state (not ours: a new state is made).
        let (own, mut p) = if self.states.len() >= 4 && !e.chance(20) {
            let k = e.below(self.states.len());
            (Some(k), self.states[k].ptr)
        } else {
            self.pick_state(e)
        };
        let before = p;
        let expect = Expect::error_if(self.state_refused(comp) || null_outer, OK);
        let (c, counts) = self.start(
            comp,
            format!("{}(*state {p:?}, null {null_outer})", V::NAMES[function]),
        );
        let outer = if null_outer { null_mut() } else { &mut p };
        // SAFETY: hostile but readable arguments; the FMU must check them.
        let got = unsafe { V::get_fmu_state(self.f, c, outer) };
        self.check(function, comp, got, expect, counts)?;
        if let (Comp::Live(i), Status::Ok) = (comp, got) {
            let m = self.live[i].m.clone();
            self.made_state(V::NAMES[function], own, before, p, m)?;
        }
        Ok(())
    }

    pub fn call_set_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::FMU_STATE_FUNCTIONS[1];
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        let fits = match (self.mirror(comp), own) {
            (Some(m), Some(k)) => m.fits(&self.states[k].m),
            _ => false,
        };
        let expect = Expect::error_if(self.state_refused(comp) || !fits, OK);
        let (c, counts) = self.start(comp, format!("{}({p:?}, ours {own:?})", V::NAMES[function]));
        // SAFETY: as above.
        let got = unsafe { V::set_fmu_state(self.f, c, p) };
        self.check(function, comp, got, expect, counts)?;
        if let (Comp::Live(i), Status::Ok, Some(k)) = (comp, got, own) {
            self.live[i].m = self.states[k].m.clone();
        }
        Ok(())
    }

    pub fn call_free_fmu_state(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::FMU_STATE_FUNCTIONS[2];
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        let (own, mut p) = self.pick_state(e);
        let not_ours = !p.is_null() && own.is_none();
        let expect = Expect::error_if(self.state_refused(comp) || null_outer || not_ours, OK);
        let (c, counts) = self.start(
            comp,
            format!(
                "{}(*state {p:?}, ours {own:?}, null {null_outer})",
                V::NAMES[function]
            ),
        );
        let outer = if null_outer { null_mut() } else { &mut p };
        // SAFETY: as above.
        let got = unsafe { V::free_fmu_state(self.f, c, outer) };
        self.check(function, comp, got, expect, counts)?;
        if let (Status::Ok, Some(k)) = (got, own) {
            if !p.is_null() {
                return Err(self.violation(format!("{} left the pointer set", V::NAMES[function])));
            }
            self.states.remove(k);
        }
        Ok(())
    }

    pub fn call_serialized_size(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::FMU_STATE_FUNCTIONS[3];
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        let null_size = !self.legal && e.chance(8);
        let expect = Expect::error_if(self.state_refused(comp) || null_size || own.is_none(), OK);
        let mut size = 0usize;
        let (c, counts) = self.start(
            comp,
            format!(
                "{}({p:?}, ours {own:?}, null {null_size})",
                V::NAMES[function]
            ),
        );
        let out = if null_size { null_mut() } else { &mut size };
        // SAFETY: as above.
        let got = unsafe { V::serialized_size(self.f, c, p, out) };
        self.check(function, comp, got, expect, counts)?;
        if got == Status::Ok && size < 32 {
            return Err(self.violation(format!("serialized size {size}")));
        }
        Ok(())
    }

    pub fn call_serialize(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::FMU_STATE_FUNCTIONS[4];
        let comp = self.pick_comp(e);
        let (own, p) = self.pick_state(e);
        // The true size, from an instance that can answer.
        let size = match (own, self.live.first()) {
            (Some(_), Some(l)) => {
                let mut s = 0usize;
                // SAFETY: one of our states, a live instance, a local out-argument.
                let st = unsafe { V::serialized_size(self.f, l.c, p, &mut s) };
                if l.m.alive() && st != Status::Ok {
                    return Err(self.violation(format!(
                        "{} failed on a valid state",
                        V::NAMES[V::FMU_STATE_FUNCTIONS[3]]
                    )));
                }
                s
            }
            _ => 64,
        };
        let (given, mut buf, null_buf) = match if self.legal { 9 } else { e.below(10) } {
            0 => (size + 1, vec![0u8; size + 1], false),
            1 if size > 0 => (size - 1, vec![0u8; size - 1], false),
            2 => (size, Vec::new(), true),
            3 => (HUGE_COUNTS[e.below(3)], Vec::new(), true),
            _ => (size, vec![0u8; size], false),
        };
        let refused = self.state_refused(comp) || own.is_none() || given != size || null_buf;
        let expect = Expect::error_if(refused, OK);
        let (c, counts) = self.start(
            comp,
            format!(
                "{}({p:?}, ours {own:?}, size {given} of {size}, null {null_buf})",
                V::NAMES[function]
            ),
        );
        let bytes = if null_buf {
            null_mut()
        } else {
            buf.as_mut_ptr()
        };
        // SAFETY: `given` bytes at `bytes` unless it is null or the size is wrong,
        // which the FMU must refuse before writing.
        let got = unsafe { V::serialize(self.f, c, p, bytes, given) };
        self.check(function, comp, got, expect, counts)?;
        if let (Status::Ok, Some(k)) = (got, own) {
            if self.serialized.len() >= 6 {
                self.serialized.remove(0);
            }
            let m = self.states[k].m.clone();
            self.serialized.push((buf, m));
        }
        Ok(())
    }

    /// The bytes to deserialize: a state of ours (intact with its model, or
    /// damaged), another FMU's, or noise; and the size passed.
    fn pick_bytes(
        &mut self,
        e: &mut impl Entropy,
    ) -> (Vec<u8>, usize, bool, Option<Mirror<V::State>>) {
        if !self.serialized.is_empty() && e.chance(85) {
            let (good, m) = self.serialized[e.below(self.serialized.len())].clone();
            let len = good.len();
            match if self.legal { 11 } else { e.below(12) } {
                0 => (good[..len - 1].to_vec(), len - 1, false, None),
                1 => {
                    // A truncated copy, passed with its own length.
                    let b = good[..e.below(len)].to_vec();
                    let n = b.len();
                    (b, n, false, None)
                }
                2 => {
                    let mut b = good;
                    b.push(e.below(256) as u8);
                    let n = b.len();
                    (b, n, false, None)
                }
                3 | 4 => {
                    // One bit flipped anywhere: the checksum catches what parses.
                    let mut b = good;
                    let at = e.below(len);
                    b[at] ^= 1 << e.below(8);
                    (b, len, false, None)
                }
                5 => (Vec::new(), len, true, None),
                6 => (Vec::new(), HUGE_COUNTS[e.below(3)], true, None),
                _ => (good, len, false, Some(m)),
            }
        } else if !self.foreign_bytes.is_empty() && e.chance(50) {
            let b = self.foreign_bytes.to_vec();
            let n = b.len();
            (b, n, false, None)
        } else {
            let b: Vec<u8> = (0..e.below(80)).map(|_| e.below(256) as u8).collect();
            let n = b.len();
            (b, n, false, None)
        }
    }

    pub fn call_deserialize(&mut self, e: &mut impl Entropy) -> Result<(), Violation> {
        let function = V::FMU_STATE_FUNCTIONS[5];
        let comp = self.pick_comp(e);
        let null_outer = !self.legal && e.chance(5);
        // The target: null (a new state), one of ours (overwritten), the zeroed buffer.
        let (own, mut p) = match e.below(4) {
            0 if !self.states.is_empty() => {
                let k = e.below(self.states.len());
                (Some(k), self.states[k].ptr)
            }
            1 => (None, self.zero_ptr()),
            _ => (None, null_mut()),
        };
        let before = p;
        let (bytes, size, null_bytes, model) = self.pick_bytes(e);
        let refused = self.state_refused(comp) || null_outer || null_bytes && size > 0;
        let expect = match (&model, self.mirror(comp)) {
            _ if refused => ERROR,
            (Some(m), Some(inst)) if inst.fits(m) => {
                if m.restore_may_refuse() {
                    Expect::OneOf(OK_OR_ERROR)
                } else {
                    OK
                }
            }
            _ => ERROR,
        };
        let (c, counts) = self.start(comp, format!(
            "{}({} bytes, size {size}, null {null_bytes}, into {p:?} ours {own:?}, null {null_outer}, intact {})",
            V::NAMES[function],
            bytes.len(),
            model.is_some()
        ));
        let data = if null_bytes { null() } else { bytes.as_ptr() };
        let outer = if null_outer { null_mut() } else { &mut p };
        // SAFETY: `size` bytes at `data` unless it is null (refused when size > 0).
        let got = unsafe { V::deserialize(self.f, c, data, size, outer) };
        self.check(function, comp, got, expect, counts)?;
        if got == Status::Ok {
            let m = model.expect("only intact states are accepted");
            self.made_state(V::NAMES[function], own, before, p, m)?;
        } else if p != before {
            return Err(self.violation(format!(
                "a refused {} changed the state pointer",
                V::NAMES[function]
            )));
        }
        Ok(())
    }
}
