#![cfg(target_arch = "wasm32")]
use wasm_bindgen_test::*;
#[wasm_bindgen_test]
fn smoke() { assert_eq!(parafoil_planner::wasm::version(), "0.1.0"); }
