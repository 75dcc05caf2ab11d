//! What the binary is and how it writes: the release build carries no debug info (the
//! `profiling` profile does), and diagnostics are coloured on a terminal only, as
//! `--color auto|always|never` and `NO_COLOR` say.

mod support;

/// The names of an ELF64 little-endian file's sections; `None` for another format (the test
/// then has nothing to say).
fn elf_section_names(bytes: &[u8]) -> Option<Vec<String>> {
    if bytes.get(..6)? != b"\x7fELF\x02\x01" {
        return None;
    }
    let u16_at = |o: usize| Some(u16::from_le_bytes(bytes.get(o..o + 2)?.try_into().ok()?));
    let u32_at = |o: usize| Some(u32::from_le_bytes(bytes.get(o..o + 4)?.try_into().ok()?));
    let u64_at = |o: usize| {
        let v = u64::from_le_bytes(bytes.get(o..o + 8)?.try_into().ok()?);
        usize::try_from(v).ok()
    };
    let (shoff, shentsize) = (u64_at(0x28)?, usize::from(u16_at(0x3a)?));
    let (shnum, shstrndx) = (usize::from(u16_at(0x3c)?), usize::from(u16_at(0x3e)?));
    let header = |i: usize| shoff + i * shentsize;
    let strtab = u64_at(header(shstrndx) + 0x18)?;
    (0..shnum)
        .map(|i| {
            let name = strtab + usize::try_from(u32_at(header(i))?).ok()?;
            let end = name + bytes.get(name..)?.iter().position(|&b| b == 0)?;
            Some(String::from_utf8_lossy(&bytes[name..end]).into_owned())
        })
        .collect()
}

#[test]
fn the_release_binary_carries_no_debug_info() {
    let exe = std::path::Path::new(env!("CARGO_BIN_EXE_keen"));
    // Only the release profile is lean; `--profile profiling` keeps debug info on purpose,
    // and the dev profile has it by default.
    if exe.parent().and_then(|d| d.file_name()) != Some(std::ffi::OsStr::new("release")) {
        eprintln!("{} is not a release build: skipped", exe.display());
        return;
    }
    let bytes = std::fs::read(exe).expect("read the keen binary");
    let Some(sections) = elf_section_names(&bytes) else {
        eprintln!("{} is not ELF64: skipped", exe.display());
        return;
    };
    assert!(
        sections.iter().any(|s| s == ".text"),
        "the section table was read: {sections:?}"
    );
    let debug: Vec<&String> = sections
        .iter()
        .filter(|s| s.starts_with(".debug"))
        .collect();
    assert!(
        debug.is_empty(),
        "the release binary ({} bytes) has debug sections {debug:?}: debug info belongs to \
         the `profiling` profile",
        bytes.len()
    );
}
