//! Both packaged binaries load on old Linux: the glibc symbol versions they require
//! (their ELF version-needs table, which the dynamic loader checks) are at most
//! GLIBC_2.17, and so is the version of every imported dynamic symbol. The binaries
//! are read from the packaged .fmu archives, as a user receives them.

use fmu_build::toolchain::GLIBC_VERSION;
use object::read::elf::{ElfFile64, SectionHeader, Sym};
use object::Endianness;
use std::io::Read;

/// The binary `binaries/linux64/<id>.so` of a packaged FMU.
fn packaged_binary(spec: &fmu_build::FmuSpec) -> Vec<u8> {
    fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(spec);
    let file = std::fs::File::open(&path).expect("the FMU is packaged");
    let mut zip = zip::ZipArchive::new(file).expect("an FMU is a zip archive");
    let name = format!("binaries/linux64/{}.so", spec.model_identifier());
    let mut entry = zip.by_name(&name).expect("the FMU has its linux64 binary");
    let mut data = Vec::new();
    entry.read_to_end(&mut data).expect("readable");
    data
}

/// `GLIBC_2.29` -> (2, 29); None for other version names (GCC_3.0, ...).
fn glibc_version(name: &str) -> Option<(u32, u32)> {
    let rest = name.strip_prefix("GLIBC_")?;
    let mut parts = rest.split('.').map(|p| p.parse::<u32>().ok());
    let major = parts.next()??;
    let minor = parts.next().flatten().unwrap_or(0);
    Some((major, minor))
}

/// (library, version) pairs of the version-needs table (SHT_GNU_VERNEED).
fn needed_versions(data: &[u8]) -> Vec<(String, String)> {
    let elf = ElfFile64::<Endianness>::parse(data).expect("a 64-bit ELF file");
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let mut out = Vec::new();
    for section in sections.iter() {
        let Some((mut needs, link)) = section.gnu_verneed(endian, data).expect("readable") else {
            continue;
        };
        let strings = sections.strings(endian, data, link).expect("string table");
        while let Some((need, mut aux)) = needs.next().expect("readable") {
            let file = String::from_utf8_lossy(need.file(endian, strings).expect("name"));
            while let Some(a) = aux.next().expect("readable") {
                let version = String::from_utf8_lossy(a.name(endian, strings).expect("name"));
                out.push((file.to_string(), version.to_string()));
            }
        }
    }
    out
}

/// (symbol, version) of every undefined (imported) dynamic symbol with a version.
fn imported_symbol_versions(data: &[u8]) -> Vec<(String, String)> {
    let elf = ElfFile64::<Endianness>::parse(data).expect("a 64-bit ELF file");
    let endian = elf.endian();
    let sections = elf.elf_section_table();
    let versions = sections
        .versions(endian, data)
        .expect("readable")
        .expect("a binary linked against glibc has version tables");
    let symbols = sections
        .symbols(endian, data, object::elf::SHT_DYNSYM)
        .expect("a dynamic symbol table");
    let mut out = Vec::new();
    for (index, sym) in symbols.iter().enumerate() {
        if !sym.is_undefined(endian) || sym.st_name(endian) == 0 {
            continue;
        }
        let name = String::from_utf8_lossy(sym.name(endian, symbols.strings()).expect("name"));
        let version_index = versions.version_index(endian, object::SymbolIndex(index));
        if let Some(v) = versions.version(version_index).expect("readable") {
            out.push((
                name.to_string(),
                String::from_utf8_lossy(v.name()).to_string(),
            ));
        }
    }
    out
}

#[test]
fn the_packaged_binaries_need_at_most_glibc_2_17() {
    let (major, minor) = GLIBC_VERSION;
    for spec in fmu_build::ALL {
        let id = spec.model_identifier();
        let data = packaged_binary(&spec);
        let needed = needed_versions(&data);
        let glibc: Vec<_> = needed
            .iter()
            .filter_map(|(_, v)| glibc_version(v).map(|n| (n, v)))
            .collect();
        assert!(
            !glibc.is_empty(),
            "{id}: no GLIBC_ version needed at all: {needed:?}"
        );
        let imports = imported_symbol_versions(&data);
        let too_new: Vec<String> = imports
            .iter()
            .filter(|(_, v)| glibc_version(v).is_some_and(|n| n > (major, minor)))
            .map(|(s, v)| format!("{s}@{v}"))
            .collect();
        let newest = glibc.iter().map(|(n, _)| *n).max().expect("not empty");
        assert!(
            newest <= (major, minor) && too_new.is_empty(),
            "{id}.so needs GLIBC_{}.{} (symbols {too_new:?}); the FMUs must load with glibc \
             {major}.{minor}: package them with cargo-zigbuild (bash tests/setup-venv.sh installs it)",
            newest.0,
            newest.1
        );
        // Only glibc's own libraries, no libgcc_s or libstdc++ (Zig links the unwinder in).
        for (file, version) in &needed {
            assert!(
                file.starts_with("lib") && file.contains(".so.") || file.starts_with("ld-linux"),
                "{id}: needs {version} of {file}"
            );
            assert!(
                version.starts_with("GLIBC_"),
                "{id}: needs {version} of {file}, which is not a glibc version"
            );
        }
        println!(
            "{id}.so: newest required glibc symbol version GLIBC_{}.{} ({} imported symbols)",
            newest.0,
            newest.1,
            imports.len()
        );
    }
}

#[test]
fn the_version_reader_sees_a_newer_glibc() {
    // The reader itself: this test binary was linked against this machine's glibc, so
    // it needs a newer version than 2.17 (and the parse must find it).
    let exe = std::fs::read(std::env::current_exe().expect("test binary")).expect("readable");
    let newest = needed_versions(&exe)
        .iter()
        .filter_map(|(_, v)| glibc_version(v))
        .max()
        .expect("the test binary needs some GLIBC_ version");
    assert!(newest > GLIBC_VERSION, "GLIBC_{}.{}", newest.0, newest.1);
    assert!(imported_symbol_versions(&exe)
        .iter()
        .any(|(_, v)| glibc_version(v) == Some(newest)));
}

/// Names of all undefined (imported) dynamic symbols, with or without a version.
fn imported_names(data: &[u8]) -> Vec<String> {
    let elf = ElfFile64::<Endianness>::parse(data).expect("a 64-bit ELF file");
    let endian = elf.endian();
    let symbols = elf
        .elf_section_table()
        .symbols(endian, data, object::elf::SHT_DYNSYM)
        .expect("a dynamic symbol table");
    symbols
        .iter()
        .filter(|s| s.is_undefined(endian) && s.st_name(endian) != 0)
        .map(|s| String::from_utf8_lossy(s.name(endian, symbols.strings()).expect("name")).into())
        .collect()
}

#[test]
fn the_packaged_binaries_register_no_thread_local_destructor() {
    // A thread-local destructor registered with glibc (__cxa_thread_atexit_impl) keeps
    // the library mapped after dlclose until the thread ends; one registered through a
    // pthread key (Rust's fallback) would run in unmapped code. Neither is imported,
    // nor named for a run-time lookup (dlsym), so dlclose unloads the binaries
    // (fmu-build/tests/reload.rs checks that it does).
    for spec in fmu_build::ALL {
        let id = spec.model_identifier();
        let data = packaged_binary(&spec);
        let imports = imported_names(&data);
        for name in ["__cxa_thread_atexit_impl", "pthread_key_create"] {
            assert!(!imports.iter().any(|i| i == name), "{id} imports {name}");
            let named = data.windows(name.len()).any(|w| w == name.as_bytes());
            assert!(!named, "{id} names {name} (a run-time lookup)");
        }
        assert!(imports.iter().any(|i| i == "malloc"), "{id}: {imports:?}");
    }
}
