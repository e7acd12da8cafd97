//! The benchmark fixtures have the interfaces of the FMUs they stand in for: every
//! fixture variable is a variable of the FMU with the same name, type, value
//! reference and causality (their value references are assigned by the layer from
//! each model's declaration order, so this is what keeps them in step).

use fmu_build::fixtures::{TRIVIAL_CONTROLLER, TRIVIAL_PLANT};
use fmu_build::{FmuSpec, AFTC, PUMA560};

fn assert_same_interface(fixture: &FmuSpec, fmu: &FmuSpec) {
    let (f, m) = (fixture.description(), fmu.description());
    assert!(!f.definition.variables.is_empty());
    for v in &f.definition.variables {
        let w = m.by_name(&v.name).unwrap_or_else(|| {
            panic!(
                "{} of {} is not a variable of {}",
                v.name,
                fixture.model_identifier(),
                fmu.model_identifier()
            )
        });
        assert_eq!(
            (v.store(), v.value_reference, v.causality),
            (w.store(), w.value_reference, w.causality),
            "{} of {} and of {}",
            v.name,
            fixture.model_identifier(),
            fmu.model_identifier()
        );
    }
}

#[test]
fn the_trivial_plant_has_the_interface_of_puma560() {
    assert_same_interface(&TRIVIAL_PLANT, &PUMA560);
}

#[test]
fn the_trivial_controller_has_the_interface_of_aftc() {
    assert_same_interface(&TRIVIAL_CONTROLLER, &AFTC);
}
