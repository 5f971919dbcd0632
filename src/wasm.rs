//! The JS-facing API (wasm-bindgen). Thin: every function validates through the core and turns
//! [`crate::Error`] into a JS `Error` with the same message.

use wasm_bindgen::prelude::*;

use crate::model::canopy::{CanopySpec, Preset};

/// Installs the panic hook so that an unexpected panic shows in the console with its message.
#[wasm_bindgen(start)]
pub fn start() {
    console_error_panic_hook::set_once();
}

fn js_error(e: crate::Error) -> JsError {
    JsError::new(&e.to_string())
}

/// The crate version.
#[wasm_bindgen]
pub fn version() -> String {
    env!("CARGO_PKG_VERSION").to_string()
}

/// The parameters of a named canopy preset (`parafoil-1`, `parafoil-2`, `snowflake`, `x-38`).
#[wasm_bindgen(js_name = canopyPreset, unchecked_return_type = "CanopySpec")]
pub fn canopy_preset(id: &str) -> Result<JsValue, JsError> {
    let spec = Preset::from_id(id).map(Preset::spec).map_err(js_error)?;
    to_js(&spec)
}

fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, JsError> {
    value
        .serialize(&serde_wasm_bindgen::Serializer::json_compatible())
        .map_err(|e| JsError::new(&e.to_string()))
}

fn from_js<T: serde::de::DeserializeOwned>(value: JsValue, what: &str) -> Result<T, JsError> {
    serde_wasm_bindgen::from_value(value).map_err(|e| JsError::new(&format!("{what}: {e}")))
}

/// Glide performance of a canopy: validated figures the page shows.
#[derive(serde::Serialize, tsify::Tsify)]
pub struct GlidePerformance {
    /// Straight-glide angle γ_G, degrees (negative).
    pub glide_angle_deg: f64,
    /// Straight-glide sink rate at the reference density, m/s.
    pub sink_rate_ms: f64,
    /// Minimum turn radius at full ψ̇max, m.
    pub min_turn_radius_m: f64,
    /// Turn radius at the planning limit, m.
    pub planning_turn_radius_m: f64,
    /// Altitude a full turn at the planning limit costs, m (τ_360).
    pub altitude_per_turn_m: f64,
}

/// Validates a canopy and returns its glide performance.
#[wasm_bindgen(js_name = glidePerformance, unchecked_return_type = "GlidePerformance")]
pub fn glide_performance(
    #[wasm_bindgen(unchecked_param_type = "CanopySpec")] spec: JsValue,
) -> Result<JsValue, JsError> {
    let spec: CanopySpec = from_js(spec, "canopy")?;
    let c = spec.build().map_err(js_error)?;
    let perf = c.performance(c.reference_density);
    to_js(&GlidePerformance {
        glide_angle_deg: crate::frames::rad_to_deg(c.glide_angle()),
        sink_rate_ms: c.straight_sink_rate(c.reference_density),
        min_turn_radius_m: c.min_turn_radius(),
        planning_turn_radius_m: perf.min_radius,
        altitude_per_turn_m: perf.tau_360(),
    })
}
