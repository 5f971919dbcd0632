//! The checks at the JS boundary: every argument arrives as a `JsValue` and is checked here, so
//! that nothing wasm-bindgen would coerce (`'abc'` → 0, `-1` → `usize::MAX`, a number where a
//! string is expected) reaches the core, and every failure leaves as a `ParafoilError` with a
//! code, a path and the message of [`crate::Error`].
//!
//! JS objects are converted to JSON values by [`to_json`], not by `JSON.stringify`: a NaN or
//! ±Infinity field is an error naming the field (JSON would silently turn it into `null`), a
//! seed no JS number holds exactly is refused, a BigInt keeps all its digits, a function or
//! symbol is an error instead of vanishing, and cycles and depth are bounded.

use js_sys::Reflect;
use serde::de::DeserializeOwned;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::error::{join_path, json_error, Error};

#[wasm_bindgen(module = "/src/wasm/parafoil-error.js")]
extern "C" {
    /// The JS class of every error thrown across the boundary (src/wasm/parafoil-error.js).
    #[wasm_bindgen(extends = js_sys::Error)]
    pub type ParafoilError;

    #[wasm_bindgen(constructor)]
    fn new(message: &str, details: &JsValue) -> ParafoilError;
}

/// Whether `value` is an instance of the package's `ParafoilError` class (for tests).
pub fn is_parafoil_error(value: &JsValue) -> bool {
    value.has_type::<ParafoilError>()
}

/// The `ParafoilError` for `e`: the `Display` text as `message`, and `code`, `path`, `line`,
/// `column` and `reason` (the message without its location).
pub fn throw(e: &Error) -> JsValue {
    let details = js_sys::Object::new();
    let put = |key: &str, value: JsValue| {
        // Setting a property of a fresh plain object cannot fail.
        let _ = Reflect::set(&details, &JsValue::from_str(key), &value);
    };
    put("code", JsValue::from_str(e.code()));
    put("path", e.path().map_or(JsValue::NULL, JsValue::from_str));
    let position = |p: Option<usize>| p.map_or(JsValue::NULL, |v| JsValue::from_f64(v as f64));
    put("line", position(e.line()));
    put("column", position(e.column()));
    put("reason", JsValue::from_str(e.reason()));
    ParafoilError::new(&e.to_string(), &details).into()
}

/// Converts a core result for the caller.
pub fn js<T>(result: crate::Result<T>) -> Result<T, JsValue> {
    result.map_err(|e| throw(&e))
}

/// An [`Error::Argument`].
pub fn argument(name: &str, message: impl Into<String>) -> Error {
    Error::Argument {
        name: name.to_string(),
        message: message.into(),
    }
}

/// What a JS value is, for messages: `a string ("abc")`, `a number (-1)`, `undefined`.
pub fn describe(value: &JsValue) -> String {
    if value.is_undefined() {
        "undefined".into()
    } else if value.is_null() {
        "null".into()
    } else if let Some(s) = value.as_string() {
        let shown: String = s.chars().take(40).collect();
        let more = if shown.len() < s.len() { "…" } else { "" };
        format!("a string ({shown:?}{more})")
    } else if let Some(n) = value.as_f64() {
        format!("a number ({})", number_text(n))
    } else if let Some(b) = value.as_bool() {
        format!("a boolean ({b})")
    } else if value.is_bigint() {
        "a BigInt".into()
    } else if value.is_function() {
        "a function".into()
    } else if value.is_symbol() {
        "a symbol".into()
    } else if js_sys::Array::is_array(value) {
        "an array".into()
    } else {
        "an object".into()
    }
}

/// A JS number as JS prints it (`NaN`, `Infinity`, `-1`, `1.5`).
fn number_text(n: f64) -> String {
    if n.is_nan() {
        "NaN".into()
    } else if n.is_infinite() {
        if n > 0.0 { "Infinity" } else { "-Infinity" }.into()
    } else {
        format!("{n}")
    }
}

/// A required string argument.
pub fn string_arg(value: &JsValue, name: &str) -> Result<String, Error> {
    value
        .as_string()
        .ok_or_else(|| argument(name, format!("must be a string, got {}", describe(value))))
}

/// A required integer argument in `[lo, hi]` (a JS number with no fraction).
pub fn integer_arg(value: &JsValue, name: &str, lo: usize, hi: usize) -> Result<usize, Error> {
    let bad = || {
        argument(
            name,
            format!(
                "must be an integer from {lo} to {hi}, got {}",
                describe(value)
            ),
        )
    };
    let n = value.as_f64().ok_or_else(bad)?;
    if n.is_finite() && n == n.trunc() && n >= lo as f64 && n <= hi as f64 {
        Ok(n as usize)
    } else {
        Err(bad())
    }
}

/// An optional integer argument (`undefined` or `null` = absent).
pub fn optional_integer_arg(
    value: Option<JsValue>,
    name: &str,
    lo: usize,
    hi: usize,
) -> Result<Option<usize>, Error> {
    match value {
        None => Ok(None),
        Some(v) => integer_arg(&v, name, lo, hi).map(Some),
    }
}

/// An optional string argument (`undefined` or `null` = absent).
pub fn optional_string_arg(value: Option<JsValue>, name: &str) -> Result<Option<String>, Error> {
    match value {
        None => Ok(None),
        Some(v) => string_arg(&v, name).map(Some),
    }
}

/// An optional finite number argument (`undefined` or `null` = absent).
pub fn optional_number_arg(value: Option<JsValue>, name: &str) -> Result<Option<f64>, Error> {
    let Some(v) = value else { return Ok(None) };
    match v.as_f64() {
        Some(n) if n.is_finite() => Ok(Some(n)),
        _ => Err(argument(
            name,
            format!("must be a finite number or undefined, got {}", describe(&v)),
        )),
    }
}

/// Nesting deeper than this is refused (a scenario is 4 levels deep; a cycle never ends).
const MAX_DEPTH: usize = 32;
/// At most this many values in one argument (a wind table of 5,000 levels is 20,000).
const MAX_NODES: usize = 1_000_000;

/// A JS object argument as JSON: required to be a (non-array) object; paths in errors start at
/// `root` (the argument's name, or `""` for a document such as the scenario).
pub fn object_arg(
    value: &JsValue,
    name: &str,
    what: &str,
    root: &str,
) -> Result<serde_json::Value, Error> {
    if !value.is_object() || js_sys::Array::is_array(value) || value.is_function() {
        return Err(argument(
            name,
            format!("must be {what}, got {}", describe(value)),
        ));
    }
    to_json(value, root)
}

/// A JS object argument deserialised into `T`, errors under the argument's name
/// (`navigation.time_s`).
pub fn parse_arg<T: DeserializeOwned>(value: &JsValue, name: &str, what: &str) -> Result<T, Error> {
    let json = object_arg(value, name, what, name)?;
    serde_path_to_error::deserialize(json).map_err(|e| json_error(name, e))
}

/// Converts a JS value to JSON, checking what `JSON.stringify` would let through silently;
/// errors name the path under `root`.
pub fn to_json(value: &JsValue, root: &str) -> Result<serde_json::Value, Error> {
    let mut nodes = 0;
    convert(value, root, 0, &mut nodes)
}

fn malformed(path: &str, message: impl Into<String>) -> Error {
    Error::Json {
        path: path.to_string(),
        line: None,
        column: None,
        message: message.into(),
    }
}

fn convert(
    value: &JsValue,
    path: &str,
    depth: usize,
    nodes: &mut usize,
) -> Result<serde_json::Value, Error> {
    use serde_json::Value;
    *nodes += 1;
    if *nodes > MAX_NODES {
        return Err(malformed(
            path,
            format!("more than {MAX_NODES} values in one argument"),
        ));
    }
    if depth > MAX_DEPTH {
        return Err(malformed(
            path,
            format!("nested more than {MAX_DEPTH} levels deep (a cycle?)"),
        ));
    }
    if value.is_null() || value.is_undefined() {
        return Ok(Value::Null);
    }
    if let Some(b) = value.as_bool() {
        return Ok(Value::Bool(b));
    }
    if let Some(s) = value.as_string() {
        return Ok(Value::String(s));
    }
    if let Some(n) = value.as_f64() {
        return number(n, path);
    }
    if value.is_bigint() {
        let digits = value
            .clone()
            .unchecked_into::<js_sys::BigInt>()
            .to_string(10)
            .ok()
            .map(String::from)
            .unwrap_or_default();
        return digits
            .parse::<u64>()
            .map(Value::from)
            .or_else(|_| digits.parse::<i64>().map(Value::from))
            .map_err(|_| Error::InvalidParameter {
                field: path.to_string(),
                message: format!("BigInt {digits} is outside the 64-bit integer range"),
            });
    }
    if value.is_function() || value.is_symbol() {
        return Err(malformed(
            path,
            format!("expected data, got {}", describe(value)),
        ));
    }
    if js_sys::Array::is_array(value) || js_sys::ArrayBuffer::is_view(value) {
        let array = js_sys::Array::from(value);
        let mut out = Vec::with_capacity(array.length() as usize);
        for (i, item) in array.iter().enumerate() {
            out.push(convert(&item, &format!("{path}[{i}]"), depth + 1, nodes)?);
        }
        return Ok(Value::Array(out));
    }
    let object: &js_sys::Object = value.unchecked_ref();
    let mut map = serde_json::Map::new();
    for key in js_sys::Object::keys(object).iter() {
        let Some(name) = key.as_string() else {
            continue;
        };
        let item = Reflect::get(object, &key).unwrap_or(JsValue::UNDEFINED);
        // An `undefined` property is an absent one, as in JSON.
        if item.is_undefined() {
            continue;
        }
        let item_path = join_path(path, &name);
        map.insert(name, convert(&item, &item_path, depth + 1, nodes)?);
    }
    Ok(Value::Object(map))
}

/// 2^53: from here on a JS number no longer holds every integer.
const TWO_POW_53: f64 = 9_007_199_254_740_992.0;

fn number(n: f64, path: &str) -> Result<serde_json::Value, Error> {
    if !n.is_finite() {
        return Err(Error::InvalidParameter {
            field: path.to_string(),
            message: format!("must be a finite number, got {}", number_text(n)),
        });
    }
    let is_seed = path == "seed" || path.ends_with(".seed");
    if is_seed && n == n.trunc() && n.abs() >= TWO_POW_53 {
        return Err(Error::InvalidParameter {
            field: path.to_string(),
            message: format!(
                "{n} is 2^53 or more, which a JS number does not hold exactly (it may already \
                 have been rounded); pass a BigInt or a smaller seed"
            ),
        });
    }
    // Whole numbers as JSON integers, so that integer fields (runs, seed) accept them.
    if n == n.trunc() && n.abs() < TWO_POW_53 {
        return Ok(if n < 0.0 {
            serde_json::Value::from(n as i64)
        } else {
            serde_json::Value::from(n as u64)
        });
    }
    Ok(serde_json::Number::from_f64(n).map_or(serde_json::Value::Null, serde_json::Value::Number))
}
