//! The six FMU-state calls (get, set, free, serialized size, serialize, deserialize)
//! of both C boundaries, written once: how a state pointer a master hands over is
//! recognized as one of ours, when a state is overwritten in place or allocated, and
//! the refusals with their messages. What a state holds and how it is serialized
//! stays with each version ([`SavesState`]); the words of the messages are the
//! version's ([`StateNames`]).

use crate::boundary::{slice, slice_mut, Guarded, Status};
use std::ffi::c_void;

/// A saved state behind an FMU-state pointer. `repr(C)` with the magic number and
/// the FMU's identity (GUID, instantiation token) first, at the same offsets whatever
/// the model (`S` comes after them): a pointer is checked through that header before
/// the memory is taken for a `Saved<S>`, so a state of another FMU (another model,
/// another layout) is recognized as foreign instead of being read, serialized or
/// freed as ours.
#[derive(Clone)]
#[repr(C)]
pub struct Saved<S> {
    magic: u64,
    identity: &'static str,
    pub state: S,
}

/// The first two fields of every [`Saved`].
#[repr(C)]
struct Header {
    magic: u64,
    identity: &'static str,
}

/// The words a version's messages use.
pub struct StateNames {
    /// How the standard spells the pointer: `FMUstate` (2.0), `FMUState` (3.0).
    pub pointer: &'static str,
    /// The function that makes states: `fmi2GetFMUstate`, `fmi3GetFMUState`.
    pub get: &'static str,
    /// What identifies an FMU: `GUID` (2.0), `instantiation token` (3.0).
    pub identity: &'static str,
}

/// An instance whose state can be saved, restored and serialized.
pub trait SavesState: Guarded {
    /// What a saved state holds (the instance's state machine state, its core, ...).
    type State;
    /// Marks this version's saved states ("FMI2STAT", "FMI3STAT").
    const MAGIC: u64;
    const NAMES: StateNames;
    /// The FMU's GUID or instantiation token: states of other FMUs are refused.
    fn identity(&self) -> &'static str;
    /// Counts a live state on the description (freed only when none is left).
    fn add_user(&self);
    fn remove_user(&self);
    fn save(&self) -> Self::State;
    /// Restores a state of this FMU; `Err` names why it cannot be (and changes nothing).
    fn restore(&mut self, s: &Self::State) -> Result<(), String>;
    fn serialize(&self, s: &Self::State) -> Vec<u8>;
    /// Parses and checks serialized bytes; `Err` names what was wrong.
    fn deserialize(&self, data: &[u8]) -> Result<Self::State, String>;
}

/// What an FMU-state pointer points to.
enum StateRef<'a, S> {
    /// A state made by this FMU's get or deserialize.
    Ours(&'a mut Saved<S>),
    /// A state of another FMU (its identity): never read, serialized or freed as ours.
    Foreign(&'static str),
    /// Null, misaligned or not a state.
    NotAState,
}

/// Resolves an FMU-state pointer for the instance `inst`.
///
/// # Safety
/// `s` is null or points to readable memory of at least [`Header`]'s size (a freed or
/// foreign pointer is caught by the magic number on a best-effort basis).
unsafe fn state_ref<'a, I: SavesState>(inst: &I, s: *mut c_void) -> StateRef<'a, I::State> {
    if s.is_null() || !(s as *const Saved<I::State>).is_aligned() {
        return StateRef::NotAState;
    }
    // The magic alone first: only memory that carries it is read as a header.
    if std::ptr::read(s as *const u64) != I::MAGIC {
        return StateRef::NotAState;
    }
    let header = &*(s as *const Header);
    if header.identity != inst.identity() {
        return StateRef::Foreign(header.identity);
    }
    StateRef::Ours(&mut *(s as *mut Saved<I::State>))
}

/// A state of this FMU; `None` for null, not a state, or another FMU's state.
///
/// # Safety
/// As for [`state_ref`].
unsafe fn ours<'a, I: SavesState>(inst: &I, s: *mut c_void) -> Option<&'a mut Saved<I::State>> {
    match state_ref(inst, s) {
        StateRef::Ours(saved) => Some(saved),
        _ => None,
    }
}

/// Stores `state` at `*out`: in place when `*out` is a state of this FMU (the standard
/// lets a master hand a state back to be overwritten), else in a new allocation.
///
/// # Safety
/// `out` is non-null and valid for reads and writes.
unsafe fn store<I: SavesState>(inst: &I, out: *mut *mut c_void, state: I::State) {
    match ours(inst, *out) {
        Some(existing) => existing.state = state,
        None => {
            inst.add_user();
            let saved = Saved {
                magic: I::MAGIC,
                identity: inst.identity(),
                state,
            };
            *out = Box::into_raw(Box::new(saved)) as *mut c_void;
        }
    }
}

#[cold]
#[inline(never)]
fn not_a_state<I: SavesState>(inst: &mut I, function: &str) -> Status {
    let n = &I::NAMES;
    inst.fail(
        function,
        &format!("{} is null or not a state made by {}", n.pointer, n.get),
    )
}

/// fmi2GetFMUstate, fmi3GetFMUState.
///
/// # Safety
/// FMI pointer rules: `out` is null or valid for reads and writes.
pub unsafe fn get<I: SavesState>(inst: &mut I, function: &str, out: *mut *mut c_void) -> Status {
    if out.is_null() {
        return inst.fail(function, &format!("{} is null", I::NAMES.pointer));
    }
    let state = inst.save();
    store(inst, out, state);
    Status::Ok
}

/// fmi2SetFMUstate, fmi3SetFMUState.
///
/// # Safety
/// As for [`state_ref`].
pub unsafe fn set<I: SavesState>(inst: &mut I, function: &str, s: *mut c_void) -> Status {
    match state_ref(inst, s) {
        StateRef::Ours(saved) => match inst.restore(&saved.state) {
            Ok(()) => Status::Ok,
            Err(why) => inst.fail(function, &why),
        },
        StateRef::Foreign(identity) => inst.fail(
            function,
            &format!(
                "the FMU state belongs to another FMU ({} {identity})",
                I::NAMES.identity
            ),
        ),
        StateRef::NotAState => not_a_state(inst, function),
    }
}

/// fmi2FreeFMUstate, fmi3FreeFMUState: a null state is nothing to free.
///
/// # Safety
/// `s` is null or valid for reads and writes; `*s` as for [`state_ref`].
pub unsafe fn free<I: SavesState>(inst: &mut I, function: &str, s: *mut *mut c_void) -> Status {
    let n = &I::NAMES;
    if s.is_null() {
        return inst.fail(function, &format!("{} pointer is null", n.pointer));
    }
    if (*s).is_null() {
        return Status::Ok;
    }
    match ours(inst, *s) {
        Some(saved) => {
            saved.magic = 0;
            drop(Box::from_raw(*s as *mut Saved<I::State>));
            *s = std::ptr::null_mut();
            inst.remove_user();
            Status::Ok
        }
        None => inst.fail(
            function,
            &format!("{} is not a state made by this FMU's {}", n.pointer, n.get),
        ),
    }
}

/// fmi2SerializedFMUstateSize, fmi3SerializedFMUStateSize.
///
/// # Safety
/// `size` is null or valid for writes; `s` as for [`state_ref`].
pub unsafe fn serialized_size<I: SavesState>(
    inst: &mut I,
    function: &str,
    s: *mut c_void,
    size: *mut usize,
) -> Status {
    if size.is_null() {
        return inst.fail(function, "size is null");
    }
    match ours(inst, s) {
        Some(saved) => {
            *size = inst.serialize(&saved.state).len();
            Status::Ok
        }
        None => not_a_state(inst, function),
    }
}

/// fmi2SerializeFMUstate, fmi3SerializeFMUState: `size` must be the serialized size.
///
/// # Safety
/// `bytes` is null or valid for `size` writes; `s` as for [`state_ref`].
pub unsafe fn serialize<I: SavesState>(
    inst: &mut I,
    function: &str,
    s: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    let Some(saved) = ours(inst, s) else {
        return not_a_state(inst, function);
    };
    let data = inst.serialize(&saved.state);
    if data.len() != size {
        return inst.fail(
            function,
            &format!(
                "size {size} given, the serialized state has {} bytes",
                data.len()
            ),
        );
    }
    let Some(out) = slice_mut(bytes, size) else {
        return inst.fail(function, "serializedState is null");
    };
    out.copy_from_slice(&data);
    Status::Ok
}

/// fmi2DeSerializeFMUstate, fmi3DeserializeFMUState: the bytes are checked
/// ([`SavesState::deserialize`]) before anything is stored.
///
/// # Safety
/// `bytes` is null or valid for `size` reads; `out` is null or valid for reads and
/// writes.
pub unsafe fn deserialize<I: SavesState>(
    inst: &mut I,
    function: &str,
    bytes: *const u8,
    size: usize,
    out: *mut *mut c_void,
) -> Status {
    if out.is_null() {
        return inst.fail(function, &format!("{} is null", I::NAMES.pointer));
    }
    let Some(data) = slice(bytes, size) else {
        return inst.fail(function, "serializedState is null");
    };
    match inst.deserialize(data) {
        Ok(state) => {
            store(inst, out, state);
            Status::Ok
        }
        Err(e) => inst.fail(function, &format!("refused: {e}")),
    }
}

/// The six FMU-state entry points of a version's C ABI, in the module of its firewall
/// `call::<M>(instance, function, mask, body)`: `$c` the instance pointer, `$status`
/// the status, `$byte` the element of a serialized state, `$mask` the allowed states
/// and the six function names (get, set, free, serialized size, serialize,
/// deserialize), each a call of this module's function.
#[doc(hidden)]
#[macro_export]
macro_rules! fmu_state_entry_points {
    (
        $c:ty, $status:ty, $byte:ty, $mask:expr,
        [$get:literal, $set:literal, $free:literal, $size:literal, $serialize:literal, $deserialize:literal]
    ) => {
        $crate::firewalled_entry_points! {
            call, $c, $status, $crate::fmi_model::Model;
            get_fmu_state(state: *mut *mut std::ffi::c_void) = $get, $mask
                => |inst| $crate::fmu_state::get(inst, $get, state);
            set_fmu_state(state: *mut std::ffi::c_void) = $set, $mask
                => |inst| $crate::fmu_state::set(inst, $set, state);
            free_fmu_state(state: *mut *mut std::ffi::c_void) = $free, $mask
                => |inst| $crate::fmu_state::free(inst, $free, state);
            serialized_fmu_state_size(state: *mut std::ffi::c_void, size: *mut usize) = $size, $mask
                => |inst| $crate::fmu_state::serialized_size(inst, $size, state, size);
            serialize_fmu_state(state: *mut std::ffi::c_void, bytes: *mut $byte, size: usize)
                = $serialize, $mask
                => |inst| $crate::fmu_state::serialize(inst, $serialize, state, bytes as *mut u8, size);
            deserialize_fmu_state(bytes: *const $byte, size: usize, state: *mut *mut std::ffi::c_void)
                = $deserialize, $mask
                => |inst| $crate::fmu_state::deserialize(inst, $deserialize, bytes as *const u8, size, state);
        }
    };
}
