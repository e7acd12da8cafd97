//! fmi2Instantiate: refusals, null arguments, the logger's environment, debug
//! logging categories.

use crate::common::*;

#[test]
fn instantiate_refusals_are_logged() {
    let fmu = load();
    let guid = fmu.info.guid.clone();
    let uri = fmu.resource_uri();
    let refused = |name: &str, ty: c_int, g: &str, u: Option<&str>| match fmu
        .instantiate_with(name, ty, g, u, false)
    {
        Err(InstantiateError::Refused { log }) => log.join("; "),
        other => panic!(
            "instantiate({name}, {ty}, {g}, {u:?}) must return NULL: {:?}",
            other.err()
        ),
    };
    let e = refused(
        "guid",
        1,
        "{00000000-0000-0000-0000-000000000000}",
        Some(&uri),
    );
    assert!(e.contains("fmi2Instantiate") && e.contains("GUID"), "{e}");
    // The GUID the binary checks is the one of the packaged modelDescription.xml.
    assert!(e.contains(&guid), "{e}");
    // The plant implements Model Exchange (0) and Co-Simulation (1); nothing else.
    let e = refused("unknown type", 2, &guid, Some(&uri));
    assert!(e.contains("fmuType 2"), "{e}");
    let e = refused("", 1, &guid, Some(&uri));
    assert!(e.contains("instanceName"), "{e}");
    let e = refused("http", 1, &guid, Some("http://example.com/resources"));
    assert!(e.contains("not a file: URI"), "{e}");
    let e = refused("remote", 1, &guid, Some("file://elsewhere/resources"));
    assert!(e.contains("remote host"), "{e}");
    let e = refused("escape", 1, &guid, Some("file:///tmp/a%2"));
    assert!(e.contains("percent escape"), "{e}");

    // Accepted: percent-encoded spaces, the other file URI spellings, and NULL.
    for ok in [
        Some("file:///tmp/a%20b/resources"),
        Some("file:/tmp/a%20b/resources/"),
        Some("file://localhost/tmp/resources"),
        None,
    ] {
        fmu.instantiate_with("accepted", 1, &guid, ok, false)
            .unwrap_or_else(|e| panic!("{ok:?}: {e}"));
    }
}

/// A raw fmi2Instantiate of the plant, past the checks of `fmi2_host`: the FMU,
/// its GUID, the instance name, callbacks that log into [`RAW_LOG`] under `env`
/// (the address of the test's own marker).
struct Raw {
    fmu: Fmu,
    guid: CString,
    name: CString,
    env: *mut c_void,
    callbacks: Fmi2CallbackFunctions,
}

impl Raw {
    fn new(name: &str, marker: &'static u64) -> Self {
        let fmu = load();
        let env = marker as *const u64 as *mut c_void;
        Raw {
            guid: CString::new(fmu.info.guid.clone()).unwrap(),
            name: CString::new(name).unwrap(),
            env,
            callbacks: raw_callbacks(env),
            fmu,
        }
    }

    /// fmi2Instantiate of Co-Simulation with these pointers (null or not).
    fn instantiate(
        &self,
        name: *const c_char,
        guid: *const c_char,
        callbacks: *const Fmi2CallbackFunctions,
        logging_on: bool,
    ) -> *mut c_void {
        let f = &self.fmu.functions;
        // SAFETY: C strings or null, callbacks (or null) that outlive the instance.
        unsafe { (f.fmi2Instantiate)(name, 1, guid, null(), callbacks, 0, logging_on as c_int) }
    }
}

#[test]
fn instantiate_with_null_arguments() {
    let raw = Raw::new("raw", &MARKER_NULL_ARGUMENTS);
    let (f, env) = (&raw.fmu.functions, raw.env);
    let (name, guid) = (raw.name.as_ptr(), raw.guid.as_ptr());
    // NULL instance name: refused with a logged reason.
    assert!(raw
        .instantiate(null(), guid, &raw.callbacks, false)
        .is_null());
    assert_logged(&raw_messages(env), &["fmi2Instantiate", "instanceName"]);
    // NULL GUID.
    assert!(raw
        .instantiate(name, null(), &raw.callbacks, false)
        .is_null());
    assert_logged(&raw_messages(env), &["fmi2Instantiate", "GUID"]);
    // NULL callbacks: NULL, nothing to log to.
    assert!(raw.instantiate(name, guid, null(), false).is_null());
    // No logger function at all is tolerated.
    let mut silent = raw_callbacks(env);
    silent.logger = None;
    let c = raw.instantiate(name, guid, &silent, true);
    assert!(!c.is_null());
    // SAFETY: a live instance, freed once.
    unsafe {
        assert_eq!((f.fmi2DoStep)(c, 0.0, H, 1), Fmi2Status::Error);
        (f.fmi2FreeInstance)(c);
    }
}

#[test]
fn logger_gets_the_component_environment() {
    let raw = Raw::new("environment check", &MARKER_ENVIRONMENT);
    let (f, env) = (&raw.fmu.functions, raw.env);
    let c = raw.instantiate(raw.name.as_ptr(), raw.guid.as_ptr(), &raw.callbacks, true);
    assert!(!c.is_null());
    // SAFETY: a live instance, freed once.
    unsafe {
        assert_eq!((f.fmi2EnterInitializationMode)(c), Fmi2Status::Ok);
        assert_eq!((f.fmi2ExitInitializationMode)(c), Fmi2Status::Ok);
        assert_eq!((f.fmi2DoStep)(c, 1.0, H, 1), Fmi2Status::Error);
        (f.fmi2FreeInstance)(c);
    }
    let log = RAW_LOG.lock().unwrap();
    let ours: Vec<&Logged> = log
        .iter()
        .filter(|l| l.environment == env as usize)
        .collect();
    assert!(ours.len() >= 3, "calls, events and the error are logged");
    for l in &ours {
        assert_eq!(l.instance, "environment check");
        assert!(l.category.starts_with("log"), "category {}", l.category);
    }
    let error = ours
        .iter()
        .find(|l| l.category == "logStatusError")
        .expect("the error is logged");
    assert_eq!(error.status, Fmi2Status::Error as c_int);
    assert!(error.message.contains("fmi2DoStep"), "{}", error.message);
    assert!(
        ours.iter()
            .any(|l| l.category == "logEvents" && l.message.contains("initialized")),
        "logging on: the initialization summary is logged"
    );
    // No message from another instance reached our environment.
    assert!(log
        .iter()
        .filter(|l| l.instance == "environment check")
        .all(|l| l.environment == env as usize));
}

#[test]
fn debug_logging_categories() {
    let fmu = load();
    let inst = fmu.instantiate("debug logging", false).unwrap();
    let f = inst.f();
    let unknown = CString::new("logEverything").unwrap();
    let st = unsafe { (f.fmi2SetDebugLogging)(inst.component, 1, 1, [unknown.as_ptr()].as_ptr()) };
    assert_raw_error(&inst, st, &["fmi2SetDebugLogging", "logEverything"]);

    let inst = fmu.instantiate("null categories", false).unwrap();
    let st = unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 1, 2, null()) };
    assert_raw_error(&inst, st, &["fmi2SetDebugLogging", "null"]);

    let mut inst = fmu.instantiate("log calls", false).unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    assert!(
        inst.log.messages().is_empty(),
        "calls are not logged by default"
    );
    let calls = CString::new("logCalls").unwrap();
    let st =
        unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 1, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(st, Fmi2Status::Ok);
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, H).unwrap();
    let log = inst.log.messages();
    for call in [
        "fmi2EnterInitializationMode",
        "fmi2ExitInitializationMode",
        "fmi2DoStep",
    ] {
        assert!(
            log.contains(&format!("logCalls: {call}")),
            "{call} in {log:?}"
        );
    }
    assert!(
        !log.iter().any(|m| m.starts_with("logEvents")),
        "only logCalls was enabled: {log:?}"
    );
    // Off again.
    let st =
        unsafe { (inst.f().fmi2SetDebugLogging)(inst.component, 0, 1, [calls.as_ptr()].as_ptr()) };
    assert_eq!(st, Fmi2Status::Ok);
    inst.log.clear();
    inst.do_step(H, H).unwrap();
    assert!(inst.log.messages().is_empty(), "{:?}", inst.log.messages());
    // Errors are logged whatever the verbose categories say.
    assert_error(inst.do_step(0.0, H), &["logStatusError", "fmi2DoStep"]);
}
