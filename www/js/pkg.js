// @ts-check
// Where the wasm package is served: pkg/web/ next to the page (scripts/build-pkg.sh builds it).

/** The package's module (its types from the build's pkg/web/parafoil_planner.d.ts). @typedef {typeof import('../../pkg/web/parafoil_planner.js')} Pkg */

export const PKG_URL = new URL('../pkg/web/parafoil_planner.js', import.meta.url).href;

/**
 * Imports and initialises the package; the error says what to do when it is missing.
 * @returns {Promise<Pkg>}
 */
export async function loadPackage() {
  /** @type {Pkg} */
  let mod;
  try {
    mod = await import(PKG_URL);
  } catch (e) {
    throw new Error(`the planner package could not be loaded from ${PKG_URL} (build it with scripts/build-pkg.sh): ${e instanceof Error ? e.message : String(e)}`);
  }
  await mod.default();
  return mod;
}
