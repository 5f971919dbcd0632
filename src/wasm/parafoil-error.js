// The error class every failure of the package throws (src/wasm.rs builds them from Rust's
// crate::Error). Imported by the wasm-bindgen glue and re-exported from the package entry
// (scripts/build-pkg.sh adds the export; for the CommonJS Node build it rewrites this file's
// `export` into `module.exports`).
export class ParafoilError extends Error {
  /**
   * @param {string} message the full message ("invalid canopy.glide_ratio: must be …")
   * @param {{ code?: string, path?: string | null, line?: number | null, column?: number | null, reason?: string }} [details]
   */
  constructor(message, details = {}) {
    super(message);
    this.name = 'ParafoilError';
    this.code = details.code ?? 'internal';
    this.path = details.path ?? null;
    this.line = details.line ?? null;
    this.column = details.column ?? null;
    this.reason = details.reason ?? message;
  }

  /** A plain object for postMessage or JSON (an Error's own fields are not cloned by every engine). */
  toJSON() {
    return { name: this.name, code: this.code, path: this.path, line: this.line, column: this.column, reason: this.reason, message: this.message };
  }
}
