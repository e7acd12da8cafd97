//! A master that mixes up its components (hands one FMU's instance to the other FMU
//! loaded in the same process) gets fmi2Error, not a crash or a silent misuse.

use fmi2_export::ffi::Fmi2Status;

#[test]
fn another_fmus_component_is_refused() {
    let (puma, aftc) = fmu_build::packaged_fmus();
    let mut plant = puma.instantiate("plant", false).expect("instantiate");
    let mut ctrl = aftc.instantiate("controller", false).expect("instantiate");
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
    }
    let f = &aftc.functions;
    let vr = [0u32];
    let mut x = [0.0];
    // SAFETY: the pointers are valid; only the component belongs to the other FMU.
    unsafe {
        assert_eq!(
            (f.fmi2DoStep)(plant.component, 0.0, 1e-3, 1),
            Fmi2Status::Error
        );
        assert_eq!(
            (f.fmi2GetReal)(plant.component, vr.as_ptr(), 1, x.as_mut_ptr()),
            Fmi2Status::Error
        );
        assert_eq!((f.fmi2Terminate)(plant.component), Fmi2Status::Error);
        (f.fmi2FreeInstance)(plant.component); // ignored: not an Aftc instance
        assert_eq!(
            (puma.functions.fmi2DoStep)(ctrl.component, 0.0, 1e-3, 1),
            Fmi2Status::Error
        );
    }
    // Both instances still work with their own FMU.
    plant.do_step(0.0, 1e-3).expect("plant steps");
    ctrl.do_step(0.0, 1e-3).expect("controller steps");
}
