//! The Rust declarations of `fmi2-sys` against the official FMI 2.0.5 headers
//! (`vendor/fmi2-headers/`): the same functions, common, Model Exchange and
//! Co-Simulation, each with the same parameter and result types; the same base
//! types, status values and event info.

use fmi2_sys::{Fmi2Status, FUNCTION_NAMES, MODEL_EXCHANGE_FUNCTION_NAMES, SIGNATURES};

const FUNCTION_TYPES: &str = include_str!("../vendor/fmi2-headers/fmi2FunctionTypes.h");
const TYPES_PLATFORM: &str = include_str!("../vendor/fmi2-headers/fmi2TypesPlatform.h");

/// The Model Exchange functions of the header, which a Co-Simulation-only FMU does
/// not export (written out here, independently of the list under test).
const MODEL_EXCHANGE: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

fn without_comments(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("/*") {
        out.push_str(&rest[..i]);
        let end = rest[i..].find("*/").expect("closed comment") + i + 2;
        rest = &rest[end..];
    }
    out.push_str(rest);
    out.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// A C type in a canonical form: `const* T`, `mut* T` or `T` (names dropped, arrays
/// as pointers, top-level const ignored).
fn c_type(declaration: &str) -> String {
    let d = declaration.trim();
    let (is_const, d) = match d.strip_prefix("const ") {
        Some(rest) => (true, rest.trim()),
        None => (false, d),
    };
    let base: String = d
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    let pointer = d.contains('*') || d.contains('[');
    match (pointer, is_const) {
        (true, true) => format!("const* {base}"),
        (true, false) => format!("mut* {base}"),
        (false, _) => base,
    }
}

/// A Rust type of the list in the same form (`fmi2_sys::Fmi2Real` -> `fmi2Real`).
fn rust_type(ty: &str) -> String {
    let t = ty.replace(' ', "");
    let (prefix, base) = if let Some(b) = t.strip_prefix("*const") {
        ("const* ", b)
    } else if let Some(b) = t.strip_prefix("*mut") {
        ("mut* ", b)
    } else {
        ("", t.as_str())
    };
    let base = base.rsplit("::").next().expect("a name");
    let base = match base {
        "usize" => "size_t".to_string(),
        "()" => "void".to_string(),
        "c_char" => "char".to_string(),
        other => other
            .strip_prefix("Fmi2")
            .map(|rest| format!("fmi2{rest}"))
            .unwrap_or_else(|| other.to_string()),
    };
    format!("{prefix}{base}")
}

/// Every `typedef RESULT fmi2NameTYPE(PARAMS);` of the header: (name, params, result).
fn header_functions() -> Vec<(String, Vec<String>, String)> {
    let text = without_comments(FUNCTION_TYPES);
    let mut found = Vec::new();
    for statement in text.split(';') {
        let Some(at) = statement.find("typedef ") else {
            continue;
        };
        let s = &statement[at + "typedef ".len()..];
        let Some(type_at) = s.find("TYPE") else {
            continue;
        };
        let head = &s[..type_at];
        let name_at = head.rfind("fmi2").expect("a function type name");
        let name = head[name_at..].to_string();
        let result = c_type(&head[..name_at]);
        // `const char*`: the name follows the star.
        let result = if result == "char" && head[..name_at].contains('*') {
            "const* char".to_string()
        } else {
            result
        };
        let open = s.find('(').expect("parameters");
        let close = s.rfind(')').expect("parameters");
        let params = &s[open + 1..close];
        let params = if params.trim() == "void" {
            Vec::new()
        } else {
            params.split(',').map(c_type).collect()
        };
        found.push((name, params, result));
    }
    found
}

#[test]
fn the_function_list_is_the_headers_functions_in_their_groups() {
    let header: Vec<String> = header_functions().into_iter().map(|(n, _, _)| n).collect();
    assert_eq!(header.len(), 44, "{header:?}");
    let (me, rest): (Vec<String>, Vec<String>) = header
        .iter()
        .cloned()
        .partition(|n| MODEL_EXCHANGE.contains(&n.as_str()));
    assert_eq!(rest.len(), 34, "{rest:?}");
    assert_eq!(rest, FUNCTION_NAMES.to_vec());
    assert_eq!(me, MODEL_EXCHANGE_FUNCTION_NAMES.to_vec());
    // SIGNATURES: all of them, in the header's order.
    let listed: Vec<&str> = SIGNATURES.iter().map(|(n, _, _)| *n).collect();
    assert_eq!(header, listed);
}

#[test]
fn every_signature_matches_the_header() {
    let header = header_functions();
    let mut checked = 0;
    for (name, params, result) in SIGNATURES {
        let (_, c_params, c_result) = header
            .iter()
            .find(|(n, _, _)| n == name)
            .unwrap_or_else(|| panic!("{name} is not in fmi2FunctionTypes.h"));
        let ours: Vec<String> = params.iter().map(|p| rust_type(p)).collect();
        assert_eq!(&ours, c_params, "parameters of {name}");
        assert_eq!(&rust_type(result), c_result, "result of {name}");
        checked += 1;
    }
    assert_eq!(checked, 44);
}

#[test]
fn the_event_info_is_the_headers() {
    let text = without_comments(FUNCTION_TYPES);
    let body = text
        .split("typedef struct {")
        .find(|s| s.contains("fmi2EventInfo"))
        .and_then(|s| s.split('}').next())
        .expect("the fmi2EventInfo struct");
    let fields: Vec<&str> = body
        .split(';')
        .map(str::trim)
        .filter(|f| !f.is_empty())
        .collect();
    assert_eq!(
        fields,
        [
            "fmi2Boolean newDiscreteStatesNeeded",
            "fmi2Boolean terminateSimulation",
            "fmi2Boolean nominalsOfContinuousStatesChanged",
            "fmi2Boolean valuesOfContinuousStatesChanged",
            "fmi2Boolean nextEventTimeDefined",
            "fmi2Real nextEventTime"
        ]
    );
    // Five ints, then a double at offset 24 (after 4 bytes of padding), as C lays it out.
    assert_eq!(size_of::<fmi2_sys::Fmi2EventInfo>(), 32);
    assert_eq!(
        std::mem::offset_of!(fmi2_sys::Fmi2EventInfo, next_event_time),
        24
    );
}

#[test]
fn the_base_types_and_status_values_are_the_headers() {
    let text = without_comments(TYPES_PLATFORM);
    // (declaration in the header, size of our type in bytes, expected size)
    let pointer = size_of::<*const u8>();
    for (c, rust_size, expected) in [
        (
            "typedef unsigned int fmi2ValueReference",
            size_of::<fmi2_sys::Fmi2ValueReference>(),
            4,
        ),
        (
            "typedef double fmi2Real",
            size_of::<fmi2_sys::Fmi2Real>(),
            8,
        ),
        (
            "typedef int fmi2Integer",
            size_of::<fmi2_sys::Fmi2Integer>(),
            4,
        ),
        (
            "typedef int fmi2Boolean",
            size_of::<fmi2_sys::Fmi2Boolean>(),
            4,
        ),
        ("typedef char fmi2Char", size_of::<fmi2_sys::Fmi2Char>(), 1),
        ("typedef char fmi2Byte", size_of::<fmi2_sys::Fmi2Byte>(), 1),
        (
            "typedef const fmi2Char* fmi2String",
            size_of::<fmi2_sys::Fmi2String>(),
            pointer,
        ),
        (
            "typedef void* fmi2Component",
            size_of::<fmi2_sys::Fmi2Component>(),
            pointer,
        ),
        (
            "typedef void* fmi2FMUstate",
            size_of::<fmi2_sys::Fmi2FMUstate>(),
            pointer,
        ),
    ] {
        assert!(text.contains(c), "{c} is not in fmi2TypesPlatform.h");
        assert_eq!(rust_size, expected, "{c}");
    }
    assert_eq!(
        fmi2_sys::Fmi2ValueReference::MIN,
        0,
        "fmi2ValueReference is unsigned"
    );
    let statuses = without_comments(FUNCTION_TYPES);
    let body = statuses
        .split("typedef enum {")
        .nth(1)
        .and_then(|s| s.split('}').next())
        .expect("the fmi2Status enum");
    let names: Vec<&str> = body.split(',').map(str::trim).collect();
    assert_eq!(
        names,
        [
            "fmi2OK",
            "fmi2Warning",
            "fmi2Discard",
            "fmi2Error",
            "fmi2Fatal",
            "fmi2Pending"
        ]
    );
    for (i, s) in [
        Fmi2Status::Ok,
        Fmi2Status::Warning,
        Fmi2Status::Discard,
        Fmi2Status::Error,
        Fmi2Status::Fatal,
        Fmi2Status::Pending,
    ]
    .into_iter()
    .enumerate()
    {
        assert_eq!(s as usize, i);
    }
}
