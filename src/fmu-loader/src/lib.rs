//! The version-neutral part of an FMI importer, shared by `fmi2-host` and
//! `fmi3-host`: unzip a `.fmu` into a fresh temporary folder ([`extract`]), load its
//! binary and look up its functions ([`Library`]), and collect what an instance logs
//! ([`LogSink`], [`c_text`]). Everything that depends on the FMI version (the
//! function types, the model description, the calling sequence) stays in the hosts.

// Every unsafe operation is in a block that says why it is sound.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

mod error;
pub use error::{unpack, CallError, FmiVersion, HostError, LoadError};

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Why [`extract`] failed.
#[derive(Debug, thiserror::Error)]
pub enum ExtractError {
    /// The file cannot be opened.
    #[error("{0}")]
    Open(#[source] std::io::Error),
    /// The file is not a zip archive.
    #[error("{0}")]
    Archive(#[source] zip::result::ZipError),
    /// The archive cannot be unpacked.
    #[error("{0}")]
    Extract(#[source] zip::result::ZipError),
}

/// A folder of the temporary directory that no other call (of this process or of
/// another) returns: `<prefix>-<stem>-<pid>-<counter>`.
pub fn unique_dir(prefix: &str, stem: &str) -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    std::env::temp_dir().join(format!(
        "{prefix}-{stem}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ))
}

/// Unzips the archive at `path` into a fresh [`unique_dir`] named after `prefix` and
/// the file's stem, and returns that folder.
pub fn extract(path: &Path, prefix: &str) -> Result<PathBuf, ExtractError> {
    let file = std::fs::File::open(path).map_err(ExtractError::Open)?;
    let mut archive = zip::ZipArchive::new(file).map_err(ExtractError::Archive)?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("fmu");
    let dir = unique_dir(prefix, stem);
    archive.extract(&dir).map_err(ExtractError::Extract)?;
    Ok(dir)
}

/// Why [`Library`] could not load a binary or find a function in it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum LibraryError {
    /// The path cannot be a C string.
    #[error("not a C path: {0}")]
    Path(String),
    /// dlopen refused the file, with dlerror's reason.
    #[error("dlopen: {0}")]
    Open(String),
    /// The binary has no symbol of that name.
    #[error("the binary does not export {0}")]
    Missing(String),
    /// dlclose failed.
    #[error("dlclose {0} failed")]
    Close(String),
}

/// A shared library loaded with `dlopen(RTLD_NOW | RTLD_LOCAL)`. It stays loaded
/// when dropped: a process may still hold FMU states of it, and unloading Rust
/// libraries with thread-locals is not reliably safe; [`Library::close`] unloads it
/// on purpose.
#[derive(Debug)]
pub struct Library {
    handle: *mut c_void,
    path: PathBuf,
}

// SAFETY: a dlopen handle may be used from any thread (dlsym and dlclose are
// thread-safe), and this type never writes through it.
unsafe impl Send for Library {}
// SAFETY: as for Send: the handle is only read after loading.
unsafe impl Sync for Library {}

fn c_path(path: &Path) -> Result<CString, LibraryError> {
    CString::new(path.to_string_lossy().as_bytes()).map_err(|e| LibraryError::Path(e.to_string()))
}

/// The last dlerror message.
fn dl_error() -> String {
    // SAFETY: dlerror returns null or a C string valid until the next dl call.
    let err = unsafe { libc::dlerror() };
    if err.is_null() {
        "unknown error".into()
    } else {
        // SAFETY: not null, so a NUL-terminated string owned by libdl.
        unsafe { CStr::from_ptr(err) }
            .to_string_lossy()
            .into_owned()
    }
}

impl Library {
    /// Loads the shared library at `path`.
    pub fn open(path: &Path) -> Result<Library, LibraryError> {
        let c = c_path(path)?;
        // SAFETY: loading a shared library runs its initializers; an FMU's binary
        // has none that a host must arrange for (the FMI standards require none).
        let handle = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            return Err(LibraryError::Open(dl_error()));
        }
        Ok(Library {
            handle,
            path: path.to_path_buf(),
        })
    }

    /// The file the library was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The address of the symbol `name` (never null).
    pub fn symbol(&self, name: &str) -> Result<*mut c_void, LibraryError> {
        let c = CString::new(name).map_err(|_| LibraryError::Missing(name.into()))?;
        // SAFETY: a handle from dlopen that is still loaded, and a NUL-terminated name.
        let p = unsafe { libc::dlsym(self.handle, c.as_ptr()) };
        if p.is_null() {
            Err(LibraryError::Missing(name.into()))
        } else {
            Ok(p)
        }
    }

    /// The function `name` as the function-pointer type `F`.
    ///
    /// # Safety
    /// `F` must be an `unsafe extern "C" fn` type, the type the symbol `name` has in
    /// the C headers the binary was built against (what an FMU promises for the
    /// functions of its FMI version).
    pub unsafe fn function<F: Copy>(&self, name: &str) -> Result<F, LibraryError> {
        assert_eq!(
            std::mem::size_of::<F>(),
            std::mem::size_of::<*mut c_void>(),
            "a function pointer type"
        );
        let p = self.symbol(name)?;
        // SAFETY: a non-null symbol of the library reinterpreted as a function pointer
        // of the same size, whose type is the symbol's (the caller's promise).
        Ok(unsafe { std::mem::transmute_copy::<*mut c_void, F>(&p) })
    }

    /// Unloads the library (`dlclose`) and returns whether it left the process: a
    /// binary that registered a thread-local destructor with glibc, or that another
    /// handle still holds, stays mapped.
    ///
    /// # Safety
    /// Nothing of the library (no function pointer from [`Library::function`], no
    /// instance or state it made) may be used afterwards, and `close` is called once.
    pub unsafe fn close(&self) -> Result<bool, LibraryError> {
        let c = c_path(&self.path)?;
        // SAFETY: the handle came from dlopen and is closed once, with nothing of the
        // library used afterwards (the caller's promise).
        if unsafe { libc::dlclose(self.handle) } != 0 {
            return Err(LibraryError::Close(self.path.display().to_string()));
        }
        // SAFETY: RTLD_NOLOAD only looks the library up; the handle it may return is
        // closed again at once.
        let still = unsafe { libc::dlopen(c.as_ptr(), libc::RTLD_NOW | libc::RTLD_NOLOAD) };
        if !still.is_null() {
            // SAFETY: `still` is the handle the lookup just returned, closed once.
            unsafe { libc::dlclose(still) };
        }
        Ok(still.is_null())
    }
}

/// The text of a C string from an FMU: `<null>` for a null pointer, invalid UTF-8
/// replaced.
///
/// # Safety
/// `p` is null or points to a NUL-terminated string that stays valid for the call.
pub unsafe fn c_text(p: *const c_char) -> String {
    if p.is_null() {
        "<null>".to_string()
    } else {
        // SAFETY: not null, so NUL-terminated (the caller's promise).
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Collects what an instance logs: the logger callback of each host pushes into it.
#[derive(Debug, Default)]
pub struct LogSink {
    entries: Mutex<Vec<(i32, String, String)>>,
    /// Echo to stderr as messages arrive.
    pub echo: bool,
}

impl LogSink {
    /// Records one message with its status and category.
    pub fn push(&self, status: i32, category: String, message: String) {
        if self.echo {
            eprintln!("[{category}] {message}");
        }
        if let Ok(mut e) = self.entries.lock() {
            e.push((status, category, message));
        }
    }
    /// Records a message as an FMU passes it to a host's logger callback: `env` is
    /// the callback's environment pointer, the sink the host gave at instantiation
    /// (nothing is recorded for null); null strings become `<null>`; `text` turns the
    /// message into what is kept (FMI 2.0's is a printf format without arguments).
    ///
    /// # Safety
    /// `env` is null or points to a live `LogSink`; `category` and `message` are null
    /// or NUL-terminated strings valid for the call.
    pub unsafe fn push_from_c(
        env: *mut c_void,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        text: impl FnOnce(String) -> String,
    ) {
        if env.is_null() {
            return;
        }
        // SAFETY: not null, so a live LogSink (the caller's promise).
        let sink = unsafe { &*(env as *const LogSink) };
        // SAFETY: null or NUL-terminated (the caller's promise).
        let (category, message) = unsafe { (c_text(category), c_text(message)) };
        sink.push(status, category, text(message));
    }
    /// The messages so far, as "category: message".
    pub fn messages(&self) -> Vec<String> {
        self.entries
            .lock()
            .map(|e| e.iter().map(|(_, c, m)| format!("{c}: {m}")).collect())
            .unwrap_or_default()
    }
    pub fn clear(&self) {
        if let Ok(mut e) = self.entries.lock() {
            e.clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unique_dirs_differ() {
        assert_ne!(unique_dir("fmu", "a"), unique_dir("fmu", "a"));
    }

    #[test]
    fn refusals_name_what_is_wrong() {
        let missing = unique_dir("fmu-loader-test", "missing");
        assert!(matches!(extract(&missing, "x"), Err(ExtractError::Open(_))));
        let e = Library::open(&missing).unwrap_err();
        assert!(e.to_string().starts_with("dlopen: "), "{e}");
        // The test binary itself is a loaded object with known symbols.
        let libc_so = Library::open(Path::new("libc.so.6")).expect("libc");
        assert!(libc_so.symbol("malloc").is_ok());
        assert_eq!(
            libc_so.symbol("no_such_function_here").unwrap_err(),
            LibraryError::Missing("no_such_function_here".into())
        );
    }

    #[test]
    fn a_sink_keeps_messages_in_order() {
        let sink = LogSink::default();
        sink.push(0, "a".into(), "one".into());
        sink.push(3, "b".into(), "two".into());
        assert_eq!(sink.messages(), ["a: one", "b: two"]);
        sink.clear();
        assert!(sink.messages().is_empty());
        // SAFETY: null is allowed.
        assert_eq!(unsafe { c_text(std::ptr::null()) }, "<null>");
    }
}
