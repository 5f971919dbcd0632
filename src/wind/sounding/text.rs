//! Text as users hand it over: files in UTF-8 with or without a byte-order mark, UTF-16 saved by
//! Windows editors, classic-Mac CR-only line endings. [`decode`] turns file bytes into text;
//! `prepare` normalises text every parser entry point receives (size limit, BOM, CR-only
//! endings) and refuses text that is really UTF-16 or binary with a message that says so.

use std::borrow::Cow;

use crate::error::{invalid, Result};

use super::{parse_error, MAX_TEXT_BYTES};

/// File bytes → text. UTF-8 (a leading BOM is removed) and UTF-16 LE/BE with a BOM (decoded)
/// are accepted; UTF-16 without a BOM and invalid UTF-8 are errors naming the encoding and the
/// line. `what` names the input in messages (`sounding`, `scenario`).
pub fn decode(bytes: &[u8], what: &str) -> Result<String> {
    let utf16 = |le: bool| -> Result<String> {
        let body = &bytes[2..];
        if !body.len().is_multiple_of(2) {
            return Err(invalid(
                what,
                "UTF-16 file with an odd number of bytes (cut short?): save it as UTF-8",
            ));
        }
        let units = body.chunks_exact(2).map(|c| {
            if le {
                u16::from_le_bytes([c[0], c[1]])
            } else {
                u16::from_be_bytes([c[0], c[1]])
            }
        });
        char::decode_utf16(units)
            .collect::<std::result::Result<String, _>>()
            .map_err(|_| {
                invalid(
                    what,
                    "UTF-16 file with an invalid surrogate pair: save it as UTF-8",
                )
            })
    };
    match bytes {
        [0xFF, 0xFE, ..] => utf16(true),
        [0xFE, 0xFF, ..] => utf16(false),
        _ => {
            let body = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
            match std::str::from_utf8(body) {
                Ok(s) => Ok(s.to_string()),
                Err(e) => {
                    let at = e.valid_up_to();
                    if looks_like_utf16(body) {
                        return Err(invalid(
                            what,
                            "UTF-16 file without a byte-order mark: save it as UTF-8",
                        ));
                    }
                    let line = 1 + body[..at].iter().filter(|&&b| b == b'\n').count();
                    Err(invalid(
                        what,
                        format!(
                            "not UTF-8 text: invalid byte at offset {at} (line {line}); save the \
                             file as UTF-8"
                        ),
                    ))
                }
            }
        }
    }
}

/// Every second byte zero in the first kilobyte: UTF-16 text of ASCII characters.
fn looks_like_utf16(bytes: &[u8]) -> bool {
    let head = &bytes[..bytes.len().min(1024)];
    let zeros = head.iter().filter(|&&b| b == 0).count();
    head.len() >= 4 && zeros * 3 >= head.len()
}

/// Normalises text for the parsers: the size limit, a leading BOM removed, CR-only line endings
/// turned into LF (line numbers stay those of the input). Text with NUL characters is UTF-16 (or
/// binary) read as UTF-8 and is refused with a message naming the encoding.
pub(crate) fn prepare(text: &str) -> Result<Cow<'_, str>> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(invalid(
            "sounding",
            format!(
                "input is {} bytes; at most {MAX_TEXT_BYTES} bytes (4 MiB) are accepted",
                text.len()
            ),
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(p) = text.find('\0') {
        let line = 1 + text[..p].matches('\n').count();
        let message = if looks_like_utf16(text.as_bytes()) || text.starts_with("\u{fffd}\u{fffd}") {
            "UTF-16 file (NUL bytes between the characters): save it as UTF-8".to_string()
        } else {
            "NUL character: this is a binary file, not sounding text".to_string()
        };
        return Err(parse_error(line, None, message));
    }
    if !text.contains('\r') {
        return Ok(Cow::Borrowed(text));
    }
    // CRLF stays (the parsers strip the CR); a lone CR is a line break.
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\r' && chars.peek() != Some(&'\n') {
            out.push('\n');
        } else {
            out.push(c);
        }
    }
    Ok(Cow::Owned(out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_boms_and_refuses_other_encodings() {
        assert_eq!(decode(b"\xEF\xBB\xBFab", "x").unwrap(), "ab");
        let le: Vec<u8> = [0xFF, 0xFE]
            .into_iter()
            .chain("a,b\n".encode_utf16().flat_map(u16::to_le_bytes))
            .collect();
        assert_eq!(decode(&le, "x").unwrap(), "a,b\n");
        let be: Vec<u8> = [0xFE, 0xFF]
            .into_iter()
            .chain("é".encode_utf16().flat_map(u16::to_be_bytes))
            .collect();
        assert_eq!(decode(&be, "x").unwrap(), "é");
        let no_bom: Vec<u8> = "abc,def\n"
            .encode_utf16()
            .flat_map(u16::to_le_bytes)
            .collect();
        // Valid UTF-8 (NULs are valid), refused later by `prepare`.
        let s = decode(&no_bom, "x").unwrap();
        assert!(prepare(&s).unwrap_err().to_string().contains("UTF-16"));
        let e = decode(b"ok\n\xFFbad", "sounding").unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("UTF-8"), "{e}");
    }

    #[test]
    fn cr_only_endings_become_lines() {
        assert_eq!(prepare("a\rb\r\nc\r").unwrap(), "a\nb\r\nc\n");
        assert!(matches!(prepare("a\nb").unwrap(), Cow::Borrowed(_)));
    }
}
