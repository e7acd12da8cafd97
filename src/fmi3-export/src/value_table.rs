//! The FMI 3.0 value table of an instance ([`fmi_export::value_table`], shared with
//! the FMI 2.0 layer): one slot per FMI 3.0 value reference of the description, the
//! four families of the models' variables in one table. The elements of a variable
//! are, for every model of the project, consecutive FMI 2.0 value references, so a
//! get or set moves them as one run of the store.

use crate::description::{Fmi3Description, Fmi3Type, TIME_VALUE_REFERENCE};
use fmi_export::session::StateMachine;
use fmi_export::value_table::{
    family_states, flags, settable_states, Slot, ValueTable, BOOLEAN, FLOAT64, INT32, INT64,
};

/// The slots of the variables of `d` under the state machine `S` (its states are
/// bits of a byte, so that the four families' masks fit a u32): the settable states
/// are the rules of [`crate::values`] (parameters and inputs before initialization,
/// tunable ones and inputs in Step and Event Mode, inputs in Continuous-Time Mode).
pub(crate) fn table<S: StateMachine>(d: &Fmi3Description) -> ValueTable {
    let mut slots = vec![Slot::UNUSED; d.variables.len() + 1];
    slots[TIME_VALUE_REFERENCE as usize] = Slot {
        len: 1,
        readable: 1 << FLOAT64,
        ..Slot::UNUSED
    };
    for v in &d.variables {
        let a = d.access(v.value_reference);
        let family = match v.ty {
            Fmi3Type::Float64 => FLOAT64,
            Fmi3Type::Int32 => INT32,
            Fmi3Type::Enumeration(_) => INT64,
            Fmi3Type::Boolean => BOOLEAN,
        };
        // Between events only continuous inputs change (FMI 3.0, 3.2.1).
        let states = settable_states::<S>(
            a.settable_before_init,
            a.settable_after_init,
            a.settable_after_init && a.input,
        );
        let elements = d.elements_of(a);
        let contiguous = !elements.is_empty()
            && (elements.iter().enumerate())
                .all(|(i, &e)| Some(e) == elements[0].checked_add(i as u32));
        let (lo, hi) = Slot::bounds(a.min, a.max);
        slots[v.value_reference as usize] = Slot {
            needs: a.needs,
            invalidates: a.invalidates,
            lo,
            hi,
            first: elements.first().copied().unwrap_or(0),
            len: a.len,
            settable: family_states(states, family),
            readable: 1 << family,
            flags: flags(a.computed, a.tunable, contiguous),
        };
    }
    ValueTable::new(slots)
}
