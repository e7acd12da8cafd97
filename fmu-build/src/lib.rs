//! Builds the FMUs' shared libraries, writes their model descriptions and
//! documentation from the model definitions, packages the `.fmu` archives and the
//! SSP of their closed loop. The importer that loads them again is `fmi2-host`.

pub mod docs;
mod error;
mod exit;
pub mod fixtures;
pub mod fmi3;
pub mod ssp;
pub mod toolchain;

pub use error::{BuildError, SsdError, ValueError};
pub use exit::{exit_with, exit_with_code};
use fmi2_export::{ContinuousModel, Description, Model, ModelDefinition};
use std::io::Write;
use std::path::{Path, PathBuf};

/// One FMU of the project: which crate builds its binary and which model it exports.
#[derive(Clone, Copy)]
pub struct FmuSpec {
    /// The cdylib crate.
    pub crate_name: &'static str,
    /// The file cargo writes for it (`lib<crate>.so`).
    pub library_file: &'static str,
    pub definition: fn() -> ModelDefinition,
    /// For a model also exported for Model Exchange (its cdylib's `export_fmi2!(..,
    /// model_exchange)` or `export_fmi3!(.., model_exchange)`): its continuous states
    /// ([`ContinuousModel::continuous_states`]), which the description declares.
    pub continuous_states: Option<ContinuousStates>,
}

/// [`ContinuousModel::continuous_states`] of a model: (state, derivative) names.
pub type ContinuousStates = fn() -> Vec<(String, String)>;

impl FmuSpec {
    /// The Co-Simulation FMU of model `M` whose binary the cdylib `crate_name` builds
    /// as `library_file`.
    pub const fn co_simulation<M: Model>(
        crate_name: &'static str,
        library_file: &'static str,
    ) -> FmuSpec {
        FmuSpec {
            crate_name,
            library_file,
            definition: M::definition,
            continuous_states: None,
        }
    }
    /// [`FmuSpec::co_simulation`] for a model also exported for Model Exchange.
    pub const fn with_model_exchange<M: ContinuousModel>(
        crate_name: &'static str,
        library_file: &'static str,
    ) -> FmuSpec {
        FmuSpec {
            continuous_states: Some(M::continuous_states),
            ..FmuSpec::co_simulation::<M>(crate_name, library_file)
        }
    }
    pub fn description(&self) -> Description {
        match self.continuous_states {
            Some(states) => Description::with_model_exchange((self.definition)(), states()),
            None => Description::new((self.definition)()),
        }
        .expect("model definitions are valid")
    }
    /// Whether the FMU declares Model Exchange (besides Co-Simulation).
    pub fn model_exchange(&self) -> bool {
        self.continuous_states.is_some()
    }
    pub fn model_identifier(&self) -> &'static str {
        (self.definition)().model_identifier
    }
}

/// The FMU's description (for the tools that take a `Description`).
impl From<&FmuSpec> for Description {
    fn from(spec: &FmuSpec) -> Description {
        spec.description()
    }
}

pub const PUMA560: FmuSpec =
    FmuSpec::with_model_exchange::<fmu_models::Puma560Fmu>("puma560-fmu", "libpuma560_fmu.so");

pub const AFTC: FmuSpec =
    FmuSpec::co_simulation::<fmu_models::AftcFmu>("aftc-fmu", "libaftc_fmu.so");

pub const ALL: [FmuSpec; 2] = [PUMA560, AFTC];

/// The workspace root (the folder of the top-level Cargo.toml).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-build lives one level below the workspace root")
        .to_path_buf()
}

/// Cargo's target directory.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// Where the packaged FMUs go.
pub fn fmu_dir() -> PathBuf {
    target_dir().join("fmu")
}

/// The packaged FMU of a model.
pub fn fmu_path(spec: &FmuSpec) -> PathBuf {
    fmu_dir().join(format!("{}.fmu", spec.model_identifier()))
}

/// Builds the cdylibs in release mode, against glibc 2.17 when cargo-zigbuild is
/// available ([`toolchain`]); warns on stderr when it is not.
pub fn build_libraries(specs: &[FmuSpec]) -> Result<(), BuildError> {
    let toolchain = toolchain::Toolchain::detect();
    if let Some(warning) = toolchain.warning() {
        eprintln!("fmu-build: {warning}");
    }
    let packages: Vec<&str> = specs.iter().map(|s| s.crate_name).collect();
    let mut cmd = toolchain.build_command(&packages);
    let program = cmd.get_program().to_os_string();
    let status = cmd.status().map_err(|source| BuildError::Spawn {
        program: program.clone(),
        source,
    })?;
    if !status.success() {
        return Err(BuildError::Command { program, status });
    }
    Ok(())
}

/// The built shared library of `spec` (where [`build_libraries`] writes it).
pub fn library_path(spec: &FmuSpec) -> PathBuf {
    toolchain::Toolchain::detect()
        .library_dir(&target_dir())
        .join(spec.library_file)
}

/// The current time as xs:dateTime (UTC), or SOURCE_DATE_EPOCH for reproducible builds.
pub fn date_time_now() -> String {
    let secs = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.parse::<i64>().ok())
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs() as i64)
                .unwrap_or(0)
        });
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + (month <= 2) as i64;
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

/// The committed copy of a model description.
pub fn committed_description_path(spec: &FmuSpec) -> PathBuf {
    workspace_root()
        .join("modelDescription")
        .join(format!("{}.xml", spec.model_identifier()))
}

/// Writes `modelDescription/<id>.xml` from the definition (no generation date, so
/// the file changes only when the interface does).
pub fn write_committed_description(spec: &FmuSpec) -> Result<PathBuf, BuildError> {
    write_description(committed_description_path(spec), &spec.description().xml)
}

/// Writes a committed model description `xml` at `path` (its folder made if needed).
pub(crate) fn write_description(path: PathBuf, xml: &str) -> Result<PathBuf, BuildError> {
    std::fs::create_dir_all(path.parent().expect("has a parent")).map_err(BuildError::io(&path))?;
    std::fs::write(&path, xml).map_err(BuildError::io(&path))?;
    Ok(path)
}

/// Fails when the committed model description differs from the one the code declares.
pub fn check_committed_description(spec: &FmuSpec) -> Result<(), BuildError> {
    check_description(committed_description_path(spec), &spec.description().xml)
}

/// Fails when the file at `path` is not `generated`.
pub(crate) fn check_description(path: PathBuf, generated: &str) -> Result<(), BuildError> {
    match std::fs::read_to_string(&path) {
        Err(source) => Err(BuildError::NoCommittedDescription { path, source }),
        Ok(committed) if committed != generated => Err(BuildError::StaleDescription(path)),
        Ok(_) => Ok(()),
    }
}

/// Packages one FMU from the built library: modelDescription.xml at the root,
/// `binaries/linux64/<id>.so` and `documentation/index.html`.
pub fn package(spec: &FmuSpec) -> Result<PathBuf, BuildError> {
    package_into(spec, &fmu_dir())
}

/// [`package`] into the folder `dir` (`<dir>/<id>.fmu`).
pub fn package_into(spec: &FmuSpec, dir: &Path) -> Result<PathBuf, BuildError> {
    let description = spec.description();
    let id = spec.model_identifier();
    let library = library_path(spec);
    let binary = std::fs::read(&library).map_err(BuildError::io(&library))?;
    let xml = description.xml_with_date(&date_time_now());
    let html = docs::index_html(&description);
    write_fmu(
        &dir.join(format!("{id}.fmu")),
        [
            ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
            (format!("binaries/linux64/{id}.so"), &binary, 0o755),
            ("documentation/index.html".into(), html.as_bytes(), 0o644),
        ],
    )
}

/// Writes an FMU archive `out` of `entries` (name, bytes, Unix mode), deflated; through a
/// temporary file renamed at the end, so a reader never sees half an archive. Both FMI
/// versions' packagers use it.
pub fn write_fmu<const N: usize>(
    out: &Path,
    entries: [(String, &[u8], u32); N],
) -> Result<PathBuf, BuildError> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(BuildError::io(dir))?;
    }
    let partial = out.with_extension(format!("fmu.{}.partial", std::process::id()));
    let file = std::fs::File::create(&partial).map_err(BuildError::io(&partial))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, data, mode) in entries {
        zip.start_file(name.as_str(), options.unix_permissions(mode))
            .map_err(BuildError::zip(&name))?;
        zip.write_all(data).map_err(BuildError::io(&name))?;
    }
    zip.finish().map_err(BuildError::zip(partial.display()))?;
    std::fs::rename(&partial, out).map_err(BuildError::io(out))?;
    Ok(out.to_path_buf())
}

/// Builds and packages every FMU, then the SSP of their closed loop
/// ([`ssp::package`]), then the FMI 3.0 FMUs ([`fmi3::package`]); returns the paths
/// of the FMUs, of the SSP, then of the FMI 3.0 FMUs.
pub fn build_all() -> Result<Vec<PathBuf>, BuildError> {
    build_libraries(&[ALL, fmi3::ALL].concat())?;
    let mut paths = ALL.iter().map(package).collect::<Result<Vec<_>, _>>()?;
    paths.push(ssp::package(&paths)?);
    for spec in fmi3::ALL {
        paths.push(fmi3::package(&spec)?);
    }
    Ok(paths)
}

/// For tests: builds and packages the FMUs once per test process.
pub fn ensure_packaged() -> &'static [PathBuf] {
    static BUILT: std::sync::OnceLock<Vec<PathBuf>> = std::sync::OnceLock::new();
    BUILT.get_or_init(|| build_all().unwrap_or_else(|e| panic!("building the FMUs failed: {e}")))
}

/// For tests: the packaged Puma560.fmu and Aftc.fmu, built, packaged and loaded once per
/// test process.
pub fn packaged_fmus() -> &'static (fmi2_host::Fmu, fmi2_host::Fmu) {
    static FMUS: std::sync::OnceLock<(fmi2_host::Fmu, fmi2_host::Fmu)> = std::sync::OnceLock::new();
    FMUS.get_or_init(|| {
        ensure_packaged();
        let load = |spec: &FmuSpec| {
            fmi2_host::Fmu::load(&fmu_path(spec))
                .unwrap_or_else(|e| panic!("loading {}.fmu failed: {e}", spec.model_identifier()))
        };
        (load(&PUMA560), load(&AFTC))
    })
}
