//! How the FMUs' shared libraries are compiled and linked so that they load on old
//! Linux: against glibc 2.17's symbol versions (RHEL/CentOS 7, manylinux2014), with
//! Zig's glibc stubs through `cargo-zigbuild`, both installed from PyPI into the
//! project's `.venv` (`tests/requirements.txt`).
//!
//! A binary linked against this machine's glibc asks for the versions of the symbols
//! it was linked with (`stat64@GLIBC_2.33`, `pow@GLIBC_2.29` here), and an older
//! dynamic loader refuses it. Zig links against stub libraries of the chosen glibc
//! version instead, so the binary asks for nothing newer; at run time it calls the
//! host's glibc as any binary does.
//!
//! Without cargo-zigbuild the packager falls back to a plain `cargo build` (the FMUs
//! then need this machine's glibc) and says so loudly ([`Toolchain::warning`]); the
//! test `glibc_versions` fails on such binaries.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The Rust target of the FMUs' binaries (this machine's: no other target is needed).
pub const RUST_TARGET: &str = "x86_64-unknown-linux-gnu";
/// The oldest glibc the FMUs load on: the newest symbol version they may require.
pub const GLIBC_VERSION: (u32, u32) = (2, 17);

/// The linker set-up found on this machine.
#[derive(Clone, Debug)]
pub enum Toolchain {
    /// `cargo-zigbuild`, with the Python whose `ziglang` package provides Zig (the
    /// project's `.venv`), or `None` when Zig is found by cargo-zigbuild itself.
    Zig {
        cargo_zigbuild: PathBuf,
        python: Option<PathBuf>,
    },
    /// Plain cargo: the binaries need this machine's glibc.
    Host,
}

fn runs(cmd: &mut Command) -> bool {
    cmd.stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(name))
        .find(|p| p.is_file())
}

impl Toolchain {
    /// Finds cargo-zigbuild and Zig: first in the project's `.venv`, then on `PATH`
    /// (a `zig` binary or `python3 -m ziglang`). Looked up once per process.
    pub fn detect() -> &'static Toolchain {
        static FOUND: OnceLock<Toolchain> = OnceLock::new();
        FOUND.get_or_init(|| {
            let venv = crate::workspace_root().join(".venv").join("bin");
            let (zigbuild, python) = (venv.join("cargo-zigbuild"), venv.join("python"));
            if zigbuild.is_file() && runs(Command::new(&python).args(["-m", "ziglang", "version"]))
            {
                return Toolchain::Zig {
                    cargo_zigbuild: zigbuild,
                    python: Some(python),
                };
            }
            if let Some(zigbuild) = on_path("cargo-zigbuild") {
                let zig = on_path("zig").is_some_and(|z| runs(Command::new(z).arg("version")))
                    || runs(Command::new("python3").args(["-m", "ziglang", "version"]));
                if zig {
                    return Toolchain::Zig {
                        cargo_zigbuild: zigbuild,
                        python: None,
                    };
                }
            }
            Toolchain::Host
        })
    }

    /// The cargo command that builds `packages` in release mode with this toolchain.
    pub fn build_command(&self, packages: &[&str]) -> Command {
        let mut cmd = match self {
            Toolchain::Zig {
                cargo_zigbuild,
                python,
            } => {
                let mut cmd = Command::new(cargo_zigbuild);
                if let Some(python) = python {
                    cmd.env("CARGO_ZIGBUILD_PYTHON_PATH", python);
                }
                let (major, minor) = GLIBC_VERSION;
                cmd.args([
                    "build",
                    "--release",
                    "--target",
                    &format!("{RUST_TARGET}.{major}.{minor}"),
                ]);
                cmd
            }
            Toolchain::Host => {
                let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
                let mut cmd = Command::new(cargo);
                cmd.args(["build", "--release"]);
                cmd
            }
        };
        cmd.current_dir(crate::workspace_root());
        for p in packages {
            cmd.args(["-p", p]);
        }
        cmd
    }

    /// Where the build writes the libraries: cargo-zigbuild builds for an explicit
    /// target (`target/x86_64-unknown-linux-gnu/release`), plain cargo for the host
    /// (`target/release`).
    pub fn library_dir(&self, target_dir: &Path) -> PathBuf {
        match self {
            Toolchain::Zig { .. } => target_dir.join(RUST_TARGET).join("release"),
            Toolchain::Host => target_dir.join("release"),
        }
    }

    /// The warning to print when the binaries will not load on old Linux.
    pub fn warning(&self) -> Option<String> {
        match self {
            Toolchain::Zig { .. } => None,
            Toolchain::Host => {
                let (major, minor) = GLIBC_VERSION;
                Some(format!(
                    "WARNING: cargo-zigbuild and Zig were not found (neither in the project's .venv \
                     nor on PATH), so the FMUs were linked against THIS machine's glibc: they will \
                     not load on Linux with an older glibc (RHEL 8, Ubuntu 20.04, Debian 11, \
                     manylinux2014 hosts). Run `bash tests/setup-venv.sh` (it installs both from \
                     PyPI into .venv) and package again to get binaries that need at most \
                     glibc {major}.{minor}."
                ))
            }
        }
    }
}
