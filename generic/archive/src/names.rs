//! Which entry names are accepted, and the one normal form they are compared and stored in.
//!
//! A name becomes a path under the extraction directory, so it must be relative and must not
//! climb out: no `..`, no leading `/`, and none of the Windows spellings of an absolute path
//! or of a separator (`C:\x`, `C:x`, `\\server\share`, `..\x`), since the same archive is
//! extracted on Windows too and zip names use `/` only (APPNOTE 4.4.17). Control characters
//! (NUL first: it truncates a path in C) are refused too. Empty and `.` components are
//! harmless and dropped, so `a//b`, `./a/b` and `a/b` are the same name, which is what the
//! duplicate check compares.

/// The rule a name breaks, or its normal form: its components joined by `/`, without a
/// leading or trailing `/` (whether it names a directory is kept apart, by the caller).
pub(crate) fn normalise(name: &str) -> Result<String, &'static str> {
    if name.is_empty() {
        return Err("has an empty name");
    }
    if name.contains('\0') {
        return Err("has a NUL byte in its name");
    }
    if name.chars().any(char::is_control) {
        return Err("has a control character in its name");
    }
    if name.starts_with('/') {
        return Err("is an absolute path (starts with '/')");
    }
    if name.starts_with("\\\\") {
        return Err("is a Windows network path (starts with '\\\\')");
    }
    if name.starts_with('\\') {
        return Err("is an absolute Windows path (starts with '\\')");
    }
    let bytes = name.as_bytes();
    if bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':' {
        return Err("starts with a Windows drive letter (an absolute or drive-relative path)");
    }
    if name.contains('\\') {
        return Err("has a backslash in its name (a Windows separator; zip names use '/')");
    }
    if name.contains(':') {
        return Err("has ':' in its name (a Windows drive or alternate data stream)");
    }
    let mut components = Vec::new();
    for component in name.split('/') {
        match component {
            "" | "." => {}
            ".." => return Err("has a '..' component (it would leave the extraction directory)"),
            normal => components.push(normal),
        }
    }
    if components.is_empty() {
        return Err("names no file (only '/' and '.')");
    }
    Ok(components.join("/"))
}

/// The normal form of a name a caller looks up, so that `./a` finds entry `a/`; a name
/// that could never be an accepted entry's gives a form no entry has.
pub(crate) fn lookup_key(name: &str) -> String {
    normalise(name).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_names_are_accepted_and_normalised() {
        assert_eq!(
            normalise("modelDescription.xml").unwrap(),
            "modelDescription.xml"
        );
        assert_eq!(normalise("binaries/linux64/").unwrap(), "binaries/linux64");
        assert_eq!(normalise("./a//b/./c").unwrap(), "a/b/c");
        assert_eq!(normalise("résumé/ü.txt").unwrap(), "résumé/ü.txt");
        assert_eq!(normalise("a..b/..c").unwrap(), "a..b/..c");
    }

    #[test]
    fn escaping_and_windows_names_are_refused_with_the_rule() {
        let cases = [
            ("../evil", "'..' component"),
            ("a/../../b", "'..' component"),
            ("a/..", "'..' component"),
            ("/abs/path", "absolute path"),
            ("//x", "absolute path"),
            ("C:\\x", "drive letter"),
            ("c:x", "drive letter"),
            ("C:/x", "drive letter"),
            ("..\\x", "backslash"),
            ("a\\..\\..\\b", "backslash"),
            ("\\\\server\\share\\x", "network path"),
            ("\\x", "absolute Windows path"),
            ("a/file.txt:stream", "':'"),
            ("a\0b", "NUL"),
            ("a\nb", "control character"),
            ("", "empty name"),
            ("./", "names no file"),
            (".", "names no file"),
        ];
        for (name, rule) in cases {
            let why = normalise(name).unwrap_err();
            assert!(why.contains(rule), "{name:?}: {why}");
        }
    }

    #[test]
    fn lookups_use_the_same_normal_form() {
        assert_eq!(lookup_key("./resources/x.txt"), "resources/x.txt");
        assert_eq!(lookup_key("../x"), "");
    }
}
