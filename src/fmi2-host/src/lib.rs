//! A small FMI 2.0 Co-Simulation master: unzips a `.fmu`, reads its
//! modelDescription.xml, dlopens its binary and calls it through the C ABI, as any
//! importer would. The tests, the study runner and the benchmarks use it. What does
//! not depend on the FMI version (unzip, dlopen, dlsym, the log sink) is in
//! `fmu-loader`, shared with the FMI 3.0 host.

// Every unsafe operation of the importer is here, each in a block that says why it
// is sound.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

mod error;
pub mod xml;

pub use error::host_errors;
pub use error::{
    BinaryError, CallError, DescriptionError, Error, Fmi2, InstantiateError, LoadError,
    VariableError,
};

use fmi2_sys::{Fmi2CallbackFunctions, Fmi2CallbackLogger, Fmi2Status};
use fmu_loader::Library;
use std::collections::HashMap;
use std::ffi::{c_char, c_int, c_void, CString};
use std::path::{Path, PathBuf};
use DescriptionError::{NoAttribute, NoElement};

/// Collects what an instance logs (shared with the FMI 3.0 host); why a library did
/// not load or unload.
pub use fmu_loader::{LibraryError, LogSink};

type Vr = u32;
/// fmi2Set{Type} and fmi2Get{Type} of a type whose values are `T`.
type SetFn<T> = unsafe extern "C" fn(*mut c_void, *const Vr, usize, *const T) -> Fmi2Status;
type GetFn<T> = unsafe extern "C" fn(*mut c_void, *const Vr, usize, *mut T) -> Fmi2Status;

/// The C functions of an FMI 2.0 Co-Simulation binary and their names, declared
/// once in fmi2-sys.
pub use fmi2_sys::{
    Functions, ModelExchangeFunctions, FUNCTION_NAMES, MODEL_EXCHANGE_FUNCTION_NAMES,
};

/// The type family of a variable in the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    Enumeration,
}

#[derive(Clone, Debug)]
pub struct VariableInfo {
    pub value_reference: Vr,
    pub kind: Kind,
    pub causality: String,
    /// For enumerations: the declared type's name.
    pub declared_type: Option<String>,
}

/// What the master reads from modelDescription.xml.
#[derive(Clone, Debug, Default)]
pub struct ModelInfo {
    pub model_identifier: String,
    pub guid: String,
    pub variables: HashMap<String, VariableInfo>,
    /// Enumeration type -> item name -> value.
    pub enumerations: HashMap<String, HashMap<String, i32>>,
    pub xml: String,
}

impl ModelInfo {
    /// Reads the parts of a model description a master needs, from its start tags
    /// ([`xml::start_tags`]).
    pub fn parse(xml: &str) -> Result<ModelInfo, DescriptionError> {
        let tags = xml::start_tags(xml)?;
        let missing = |element, attribute| NoAttribute { element, attribute };
        let root = tags
            .iter()
            .find(|t| t.name == "fmiModelDescription")
            .ok_or(NoElement("fmiModelDescription"))?;
        let guid = root
            .attribute("guid")
            .ok_or(missing("fmiModelDescription", "guid"))?
            .to_string();
        let cs = tags
            .iter()
            .find(|t| t.name == "CoSimulation")
            .ok_or(NoElement("CoSimulation"))?;
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or(missing("CoSimulation", "modelIdentifier"))?
            .to_string();
        let mut enumerations: HashMap<String, HashMap<String, i32>> = HashMap::new();
        let mut variables = HashMap::new();
        // The SimpleType whose items come next, and the ScalarVariable whose type
        // element comes next.
        let mut simple_type: Option<String> = None;
        let mut pending: Option<(String, Vr, String)> = None;
        for tag in &tags {
            match tag.name.as_str() {
                "SimpleType" => {
                    let name = tag.attribute("name").ok_or(missing("SimpleType", "name"))?;
                    enumerations.insert(name.to_string(), HashMap::new());
                    simple_type = Some(name.to_string());
                }
                "Item" => {
                    let t = simple_type
                        .as_ref()
                        .ok_or(DescriptionError::ItemOutsideType)?;
                    let n = tag.attribute("name").ok_or(missing("Item", "name"))?;
                    let v = tag
                        .attribute("value")
                        .and_then(|v| v.parse().ok())
                        .ok_or(missing("Item", "value"))?;
                    enumerations
                        .get_mut(t)
                        .expect("inserted with its SimpleType")
                        .insert(n.to_string(), v);
                }
                "ScalarVariable" => {
                    simple_type = None;
                    let name = tag
                        .attribute("name")
                        .ok_or(missing("ScalarVariable", "name"))?;
                    if let Some((before, _, _)) = pending {
                        return Err(DescriptionError::NoTypeElement(before));
                    }
                    let value_reference = tag
                        .attribute("valueReference")
                        .and_then(|v| v.parse().ok())
                        .ok_or(missing("ScalarVariable", "valueReference"))?;
                    let causality = tag.attribute("causality").unwrap_or("local").to_string();
                    pending = Some((name.to_string(), value_reference, causality));
                }
                element @ ("Real" | "Integer" | "Boolean" | "Enumeration" | "String") => {
                    let Some((name, value_reference, causality)) = pending.take() else {
                        // The Enumeration of a SimpleType.
                        continue;
                    };
                    let (kind, declared_type) = match element {
                        "Real" => (Kind::Real, None),
                        "Integer" => (Kind::Integer, None),
                        "Boolean" => (Kind::Boolean, None),
                        "Enumeration" => (
                            Kind::Enumeration,
                            tag.attribute("declaredType").map(str::to_string),
                        ),
                        _ => return Err(DescriptionError::UnsupportedType(name)),
                    };
                    variables.insert(
                        name,
                        VariableInfo {
                            value_reference,
                            kind,
                            causality,
                            declared_type,
                        },
                    );
                }
                _ => {
                    if let Some((name, _, _)) = pending {
                        return Err(DescriptionError::UnsupportedType(name));
                    }
                }
            }
        }
        if let Some((name, _, _)) = pending {
            return Err(DescriptionError::NoTypeElement(name));
        }
        Ok(ModelInfo {
            model_identifier,
            guid,
            variables,
            enumerations,
            xml: xml.to_string(),
        })
    }

    pub fn variable(&self, name: &str) -> Result<&VariableInfo, VariableError> {
        self.variables
            .get(name)
            .ok_or_else(|| VariableError::Unknown {
                model: self.model_identifier.clone(),
                name: name.to_string(),
            })
    }

    pub fn vr(&self, name: &str) -> Result<Vr, VariableError> {
        Ok(self.variable(name)?.value_reference)
    }

    /// Value references of `name[1]`, `name[2]`, `name[3]`.
    pub fn vr3(&self, name: &str) -> Result<[Vr; 3], VariableError> {
        Ok([
            self.vr(&format!("{name}[1]"))?,
            self.vr(&format!("{name}[2]"))?,
            self.vr(&format!("{name}[3]"))?,
        ])
    }

    /// The value of enumeration item `item` for variable `name`.
    pub fn enum_value(&self, name: &str, item: &str) -> Result<i32, VariableError> {
        let v = self.variable(name)?;
        let t = v
            .declared_type
            .as_deref()
            .ok_or_else(|| VariableError::NotEnumeration(name.to_string()))?;
        self.enumerations
            .get(t)
            .and_then(|items| items.get(item).copied())
            .ok_or_else(|| VariableError::NoItem {
                item: item.to_string(),
                enumeration: t.to_string(),
            })
    }
}

/// The function `name` of `library` as `unsafe extern "C" fn(types) -> ret`, or the
/// error of a missing symbol (`?`), in an `unsafe fn` whose caller promises that
/// `library`'s `fmi2*` symbols have the types of the FMI 2.0 headers.
macro_rules! function {
    ($library:ident, $name:ident: ($($t:ty),*) -> $ret:ty) => {
        // SAFETY: the type is the function's type in the headers (the list of fmi2-sys,
        // checked by its test), as the caller of the enclosing function promises.
        unsafe { $library.function::<unsafe extern "C" fn($($t),*) -> $ret>(stringify!($name))? }
    };
}

/// A loaded FMU: the extracted archive, its description and its binary.
pub struct Fmu {
    pub info: ModelInfo,
    pub dir: PathBuf,
    library: Library,
    pub functions: Functions,
    /// The Model Exchange functions, when the binary exports them (the description of
    /// such an FMU declares Model Exchange).
    pub model_exchange: Option<ModelExchangeFunctions>,
}

impl Fmu {
    /// Unzips `path` into a fresh temporary folder and loads its linux64 binary.
    pub fn load(path: &Path) -> Result<Fmu, LoadError> {
        let (dir, info) = fmu_loader::unpack::<Fmi2, _>(path, "fmu", ModelInfo::parse)?;
        let binary = dir
            .join("binaries/linux64")
            .join(format!("{}.so", info.model_identifier));
        let binary_error = |e: BinaryError| LoadError::Binary(binary.display().to_string(), e);
        let library = Library::open(&binary).map_err(|e| binary_error(e.into()))?;
        // SAFETY: the library just loaded is an FMI 2.0 binary, whose `fmi2*` symbols
        // have the types of the headers (what an FMU promises).
        let (functions, model_exchange) = unsafe { Self::bind(&library) }.map_err(binary_error)?;
        Ok(Fmu {
            info,
            dir,
            library,
            functions,
            model_exchange,
        })
    }

    /// Looks up the 34 common and Co-Simulation functions of the list in fmi2-sys,
    /// and the 10 Model Exchange functions: all of them, or none (a
    /// Co-Simulation-only binary); some but not all is an error.
    ///
    /// # Safety
    /// `library`'s `fmi2*` symbols must have the types of the FMI 2.0 headers.
    unsafe fn bind(
        library: &Library,
    ) -> Result<(Functions, Option<ModelExchangeFunctions>), BinaryError> {
        let found: Vec<bool> = MODEL_EXCHANGE_FUNCTION_NAMES
            .iter()
            .map(|n| library.symbol(n).is_ok())
            .collect();
        if let (true, Some(k)) = (found.contains(&true), found.iter().position(|f| !f)) {
            return Err(BinaryError::PartialModelExchange(
                MODEL_EXCHANGE_FUNCTION_NAMES[k],
            ));
        }
        let model_exchange = found.contains(&true);
        macro_rules! bind {
            (
                common { $($c:ident as $cr:ident ($($ca:ident : $ct:ty),*) -> $cret:ty;)* }
                model_exchange { $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)* }
                co_simulation { $($s:ident as $sr:ident ($($sa:ident : $st:ty),*) -> $sret:ty;)* }
            ) => {{
                let co_simulation = Functions {
                    $($c: function!(library, $c: ($($ct),*) -> $cret),)*
                    $($s: function!(library, $s: ($($st),*) -> $sret),)*
                };
                let model_exchange = if model_exchange {
                    Some(ModelExchangeFunctions {
                        $($m: function!(library, $m: ($($mt),*) -> $mret),)*
                    })
                } else {
                    None
                };
                (co_simulation, model_exchange)
            }};
        }
        let bound = || -> Result<_, LibraryError> { Ok(fmi2_sys::with_fmi2_functions!(bind)) };
        Ok(bound()?)
    }

    /// The resource location an importer passes: a percent-encoded file URI.
    pub fn resource_uri(&self) -> String {
        let path = self.dir.join("resources");
        let mut uri = String::from("file://");
        for b in path.to_string_lossy().bytes() {
            if b.is_ascii_alphanumeric() || b"/-_.~".contains(&b) {
                uri.push(b as char);
            } else {
                uri.push_str(&format!("%{b:02X}"));
            }
        }
        uri
    }

    /// Instantiates with the FMU's own GUID.
    pub fn instantiate(
        &self,
        name: &str,
        logging_on: bool,
    ) -> Result<Instance<'_>, InstantiateError> {
        self.instantiate_with(
            name,
            1,
            &self.info.guid.clone(),
            Some(&self.resource_uri()),
            logging_on,
        )
    }

    /// Instantiates with the given arguments (for tests of refusals).
    pub fn instantiate_with(
        &self,
        name: &str,
        fmu_type: c_int,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'_>, InstantiateError> {
        let log = Box::new(LogSink::default());
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(variadic_logger(log_message)),
            allocate_memory: Some(calloc_callback),
            free_memory: Some(free_callback),
            step_finished: None,
            component_environment: &*log as *const LogSink as *mut c_void,
        });
        let c_name = CString::new(name)?;
        let c_guid = CString::new(guid)?;
        let c_uri = resource_uri.map(CString::new).transpose()?;
        // SAFETY: every pointer is valid for the call (the strings and the callbacks
        // live in this frame or in the returned Instance, which owns the callbacks).
        let c = unsafe {
            (self.functions.fmi2Instantiate)(
                c_name.as_ptr(),
                fmu_type,
                c_guid.as_ptr(),
                c_uri.as_ref().map_or(std::ptr::null(), |u| u.as_ptr()),
                &*callbacks,
                0,
                logging_on as c_int,
            )
        };
        if c.is_null() {
            return Err(InstantiateError::Refused {
                log: log.messages(),
            });
        }
        Ok(Instance {
            fmu: self,
            component: c,
            log,
            _callbacks: callbacks,
        })
    }
}

impl Fmu {
    /// Unloads the binary (`dlclose`) and removes the extracted files, as a master
    /// that loads the FMU for each run does (fmpy's `simulate_fmu`); every instance
    /// is gone (they borrow the `Fmu`). Returns whether the library left the process:
    /// a binary that registered a thread-local destructor with glibc, or that another
    /// handle still holds, stays mapped.
    pub fn unload(self) -> Result<bool, LibraryError> {
        // SAFETY: `self` is consumed, so no instance of it is alive (they borrow it)
        // and its function table goes with it: nothing of the library is called
        // afterwards, and it is closed once.
        let left = unsafe { self.library.close() }?;
        drop(self); // removes the extracted files
        Ok(left)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // The library stays loaded (see `Library`); the extracted files go.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The allocateMemory callback of an importer: C's calloc.
pub extern "C" fn calloc_callback(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes (null when it cannot allocate).
    unsafe { libc::calloc(n, size) }
}
/// The freeMemory callback of an importer: C's free.
///
/// # Safety
/// `p` is null or a pointer from [`calloc_callback`] not freed yet.
pub unsafe extern "C" fn free_callback(p: *mut c_void) {
    // SAFETY: the FMU frees only what it got from calloc_callback (or null).
    unsafe { libc::free(p) }
}

/// A logger callback with the fixed arguments of `fmi2CallbackLogger` only (Rust
/// cannot define a variadic function); the message is then the format string.
pub type FixedArgsLogger =
    unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// `f` as the variadic logger type that `fmi2CallbackFunctions` holds.
pub fn variadic_logger(f: FixedArgsLogger) -> Fmi2CallbackLogger {
    // SAFETY: on the C ABIs we target (x86-64 and AArch64 System V), a callee with the
    // fixed arguments of a variadic signature can be called through it, the variadic
    // part being ignored (fmpy's ctypes callback does the same). Only the pointer's
    // type changes here; calling it stays unsafe.
    unsafe { std::mem::transmute::<FixedArgsLogger, Fmi2CallbackLogger>(f) }
}

unsafe extern "C" fn log_message(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment is null or the LogSink that the Instance passed at
    // fmi2Instantiate and owns for as long as the FMU may call back; the FMU passes
    // NUL-terminated strings or null. The message is a printf format string without
    // arguments.
    unsafe { LogSink::push_from_c(env, status, category, message, |m| m.replace("%%", "%")) };
}

/// fmi2Booleans (C ints) for a get or set of `bool`s: on the stack for the few of a
/// step, so that a master loop does not allocate per call.
enum BoolBuffer {
    Stack([c_int; 16], usize),
    Heap(Vec<c_int>),
}

impl BoolBuffer {
    fn new(n: usize) -> Self {
        if n <= 16 {
            BoolBuffer::Stack([0; 16], n)
        } else {
            BoolBuffer::Heap(vec![0; n])
        }
    }
    fn ints(&mut self) -> &mut [c_int] {
        match self {
            BoolBuffer::Stack(a, n) => &mut a[..*n],
            BoolBuffer::Heap(v) => v,
        }
    }
}

/// A saved state of an instance (`fmi2FMUstate`), usable with the instance that made
/// it (the others refuse it before calling the FMU) until
/// [`Instance::free_fmu_state`].
#[derive(Debug)]
pub struct FmuState {
    pointer: *mut c_void,
    /// The component it belongs to.
    owner: *mut c_void,
}

impl FmuState {
    /// The pointer, for calls of the raw functions.
    pub fn as_ptr(&self) -> *mut c_void {
        self.pointer
    }
}

/// One instance of a loaded FMU.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub component: *mut c_void,
    pub log: Box<LogSink>,
    _callbacks: Box<Fmi2CallbackFunctions>,
}

// SAFETY: an FMI instance may be used from another thread as long as calls are not
// concurrent, which &mut self guarantees.
unsafe impl Send for Instance<'_> {}

macro_rules! check {
    ($self:ident, $name:expr, $call:expr) => {{
        // SAFETY: a live component of this FMU, and slices whose lengths are the counts.
        let status = unsafe { $call };
        if status == Fmi2Status::Ok || status == Fmi2Status::Warning {
            Ok(())
        } else {
            Err(CallError {
                status,
                function: $name,
                log: $self.log.messages(),
            })
        }
    }};
}

impl Instance<'_> {
    pub fn f(&self) -> &Functions {
        &self.fmu.functions
    }
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CallError> {
        check!(
            self,
            "fmi2SetupExperiment",
            (self.f().fmi2SetupExperiment)(
                self.component,
                0,
                0.0,
                start,
                stop.is_some() as c_int,
                stop.unwrap_or(0.0)
            )
        )
    }
    pub fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        check!(
            self,
            "fmi2EnterInitializationMode",
            (self.f().fmi2EnterInitializationMode)(self.component)
        )
    }
    pub fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        check!(
            self,
            "fmi2ExitInitializationMode",
            (self.f().fmi2ExitInitializationMode)(self.component)
        )
    }
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        check!(
            self,
            "fmi2DoStep",
            (self.f().fmi2DoStep)(self.component, t, h, 1)
        )
    }
    pub fn terminate(&mut self) -> Result<(), CallError> {
        check!(
            self,
            "fmi2Terminate",
            (self.f().fmi2Terminate)(self.component)
        )
    }
    pub fn reset(&mut self) -> Result<(), CallError> {
        check!(self, "fmi2Reset", (self.f().fmi2Reset)(self.component))
    }
    /// fmi2Set{Type} through `function`, one value per reference.
    #[inline]
    fn set_values<T>(
        &mut self,
        name: &'static str,
        function: SetFn<T>,
        vr: &[Vr],
        v: &[T],
    ) -> Result<(), CallError> {
        if vr.len() != v.len() {
            return Err(self.count_error(name, vr.len(), v.len()));
        }
        check!(
            self,
            name,
            function(self.component, vr.as_ptr(), vr.len(), v.as_ptr())
        )
    }
    /// fmi2Get{Type} through `function`, one value per reference.
    #[inline]
    fn get_values<T>(
        &mut self,
        name: &'static str,
        function: GetFn<T>,
        vr: &[Vr],
        v: &mut [T],
    ) -> Result<(), CallError> {
        if vr.len() != v.len() {
            return Err(self.count_error(name, vr.len(), v.len()));
        }
        check!(
            self,
            name,
            function(self.component, vr.as_ptr(), vr.len(), v.as_mut_ptr())
        )
    }
    #[inline]
    pub fn set_real(&mut self, vr: &[Vr], v: &[f64]) -> Result<(), CallError> {
        let f = self.f().fmi2SetReal;
        self.set_values("fmi2SetReal", f, vr, v)
    }
    #[inline]
    pub fn get_real(&mut self, vr: &[Vr], v: &mut [f64]) -> Result<(), CallError> {
        let f = self.f().fmi2GetReal;
        self.get_values("fmi2GetReal", f, vr, v)
    }
    pub fn set_integer(&mut self, vr: &[Vr], v: &[i32]) -> Result<(), CallError> {
        let f = self.f().fmi2SetInteger;
        self.set_values("fmi2SetInteger", f, vr, v)
    }
    pub fn get_integer(&mut self, vr: &[Vr], v: &mut [i32]) -> Result<(), CallError> {
        let f = self.f().fmi2GetInteger;
        self.get_values("fmi2GetInteger", f, vr, v)
    }
    #[inline]
    pub fn set_boolean(&mut self, vr: &[Vr], v: &[bool]) -> Result<(), CallError> {
        let mut buffer = BoolBuffer::new(v.len());
        let ints = buffer.ints();
        for (o, b) in ints.iter_mut().zip(v) {
            *o = *b as c_int;
        }
        let f = self.f().fmi2SetBoolean;
        self.set_values("fmi2SetBoolean", f, vr, ints)
    }
    #[inline]
    pub fn get_boolean(&mut self, vr: &[Vr], v: &mut [bool]) -> Result<(), CallError> {
        if vr.len() != v.len() {
            return Err(self.count_error("fmi2GetBoolean", vr.len(), v.len()));
        }
        let mut buffer = BoolBuffer::new(vr.len());
        let ints = buffer.ints();
        let f = self.f().fmi2GetBoolean;
        self.get_values("fmi2GetBoolean", f, vr, ints)?;
        for (o, i) in v.iter_mut().zip(ints.iter()) {
            *o = *i != 0;
        }
        Ok(())
    }

    /// Saves the instance's state (fmi2GetFMUstate). Free it with
    /// [`Instance::free_fmu_state`] on this instance.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, CallError> {
        let mut state = std::ptr::null_mut();
        check!(
            self,
            "fmi2GetFMUstate",
            (self.f().fmi2GetFMUstate)(self.component, &mut state)
        )?;
        Ok(self.own(state))
    }

    fn own(&self, pointer: *mut c_void) -> FmuState {
        FmuState {
            pointer,
            owner: self.component,
        }
    }

    /// Refuses a get or set whose value references and values differ in number,
    /// before calling the FMU (it could not tell how many values the caller has).
    #[cold]
    #[inline(never)]
    fn count_error(&self, function: &'static str, references: usize, values: usize) -> CallError {
        CallError {
            status: Fmi2Status::Error,
            function,
            log: vec![format!(
                "{references} value references but {values} values (not called)"
            )],
        }
    }

    /// Refuses a state of another instance: an FMU need not check it.
    fn check_owner(&self, state: &FmuState, function: &'static str) -> Result<(), CallError> {
        if state.owner == self.component {
            Ok(())
        } else {
            Err(CallError {
                status: Fmi2Status::Error,
                function,
                log: vec!["the FMU state belongs to another instance (not called)".into()],
            })
        }
    }

    /// Restores a state of this instance (fmi2SetFMUstate).
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<(), CallError> {
        self.check_owner(state, "fmi2SetFMUstate")?;
        check!(
            self,
            "fmi2SetFMUstate",
            (self.f().fmi2SetFMUstate)(self.component, state.pointer)
        )
    }

    /// Frees a state of this instance (fmi2FreeFMUstate).
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<(), CallError> {
        self.check_owner(&state, "fmi2FreeFMUstate")?;
        let mut pointer = state.pointer;
        check!(
            self,
            "fmi2FreeFMUstate",
            (self.f().fmi2FreeFMUstate)(self.component, &mut pointer)
        )
    }

    /// The bytes of a state of this instance (fmi2SerializedFMUstateSize, then
    /// fmi2SerializeFMUstate).
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, CallError> {
        self.check_owner(state, "fmi2SerializeFMUstate")?;
        let mut size = 0usize;
        check!(
            self,
            "fmi2SerializedFMUstateSize",
            (self.f().fmi2SerializedFMUstateSize)(self.component, state.pointer, &mut size)
        )?;
        let mut bytes = vec![0u8; size];
        check!(
            self,
            "fmi2SerializeFMUstate",
            (self.f().fmi2SerializeFMUstate)(
                self.component,
                state.pointer,
                bytes.as_mut_ptr() as *mut c_char,
                size
            )
        )?;
        Ok(bytes)
    }

    /// A new state of this instance from serialized bytes (fmi2DeSerializeFMUstate).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, CallError> {
        let mut state = std::ptr::null_mut();
        check!(
            self,
            "fmi2DeSerializeFMUstate",
            (self.f().fmi2DeSerializeFMUstate)(
                self.component,
                bytes.as_ptr() as *const c_char,
                bytes.len(),
                &mut state
            )
        )?;
        Ok(self.own(state))
    }

    /// Sets a parameter by name: a number for Reals and Integers, an item name for
    /// enumerations, "true"/"false" for Booleans.
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<(), Error> {
        let info = self.fmu.info.variable(name)?.clone();
        let bad = |e: &dyn std::fmt::Display| VariableError::BadValue {
            name: name.to_string(),
            value: value.to_string(),
            reason: e.to_string(),
        };
        let r = match info.kind {
            Kind::Real => self.set_real(
                &[info.value_reference],
                &[value.parse::<f64>().map_err(|e| bad(&e))?],
            ),
            Kind::Integer => self.set_integer(
                &[info.value_reference],
                &[value.parse::<i32>().map_err(|e| bad(&e))?],
            ),
            Kind::Boolean => self.set_boolean(
                &[info.value_reference],
                &[value.parse::<bool>().map_err(|e| bad(&e))?],
            ),
            Kind::Enumeration => {
                let v = self.fmu.info.enum_value(name, value)?;
                self.set_integer(&[info.value_reference], &[v])
            }
        };
        Ok(r?)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is live and freed only here, once.
        unsafe { (self.fmu.functions.fmi2FreeInstance)(self.component) };
    }
}
