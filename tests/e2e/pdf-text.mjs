// The text of a PDF as Chromium's page.pdf writes it (enough for tests to find what was printed):
// objects with Flate streams, Type0 fonts with ToUnicode CMaps (bfchar/bfrange), glyph strings
// shown by Tj/TJ. One line per BT…ET block. Not a general PDF reader: no object streams, no
// encodings other than a ToUnicode CMap, no layout.
import zlib from 'node:zlib';

/** @param {Buffer} pdf @returns {string} */
export function pdfText(pdf) {
  const src = pdf.toString('latin1');
  /** @type {Map<number, { dict: string, data: string | null }>} */
  const objects = new Map();
  const objRe = /(\d+) 0 obj\b/g;
  let m;
  while ((m = objRe.exec(src))) {
    const end = src.indexOf('endobj', m.index);
    const body = src.slice(m.index + m[0].length, end);
    const s = body.indexOf('stream');
    let data = null;
    if (s >= 0) {
      const start = m.index + m[0].length + s + (body[s + 6] === '\r' ? 8 : 7);
      const stop = src.lastIndexOf('endstream', end);
      let raw = pdf.subarray(start, stop);
      if (/\/Filter\s*\/FlateDecode/.test(body.slice(0, s))) {
        try {
          raw = zlib.inflateSync(raw);
        } catch {
          raw = Buffer.alloc(0);
        }
      }
      data = raw.toString('latin1');
    }
    objects.set(Number(m[1]), { dict: s >= 0 ? body.slice(0, s) : body, data });
  }
  const hexChars = (/** @type {string} */ h) => String.fromCodePoint(...(h.match(/..../g) || []).map((x) => parseInt(x, 16)));
  /** ToUnicode CMap of a font object → glyph hex (4 digits) → text. */
  const cmapOf = (/** @type {number} */ fontObj) => {
    const tu = /\/ToUnicode\s+(\d+) 0 R/.exec(objects.get(fontObj)?.dict || '');
    const map = new Map();
    const cm = tu ? objects.get(Number(tu[1]))?.data || '' : '';
    for (const block of cm.matchAll(/beginbfchar([\s\S]*?)endbfchar/g)) {
      for (const [, g, u] of block[1].matchAll(/<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>/g)) map.set(g.toUpperCase(), hexChars(u));
    }
    for (const block of cm.matchAll(/beginbfrange([\s\S]*?)endbfrange/g)) {
      for (const [, a, b, u] of block[1].matchAll(/<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>\s*<([0-9A-Fa-f]+)>/g)) {
        const base = parseInt(u, 16);
        for (let g = parseInt(a, 16); g <= parseInt(b, 16); g++) map.set(g.toString(16).toUpperCase().padStart(4, '0'), String.fromCodePoint(base + g - parseInt(a, 16)));
      }
    }
    return map;
  };
  // Font resource names → CMaps (names are page-wide in Chromium's output).
  /** @type {Map<string, Map<string, string>>} */
  const fonts = new Map();
  for (const { dict } of objects.values()) {
    let fontDict = /\/Font\s*<<([\s\S]*?)>>/.exec(dict)?.[1];
    const ref = /\/Font\s+(\d+) 0 R/.exec(dict);
    if (!fontDict && ref) fontDict = objects.get(Number(ref[1]))?.dict;
    for (const [, name, num] of (fontDict || '').matchAll(/\/(\w+)\s+(\d+) 0 R/g)) fonts.set(name, cmapOf(Number(num)));
  }
  const lines = [];
  for (const { data } of objects.values()) {
    if (!data || !/\bBT\b/.test(data)) continue;
    for (const block of data.matchAll(/\bBT\b([\s\S]*?)\bET\b/g)) {
      let font = new Map();
      let line = '';
      for (const [, name, hex, arr] of block[1].matchAll(/\/(\w+)\s+[\d.]+\s+Tf|<([0-9A-Fa-f]*)>\s*Tj|\[([^\]]*)\]\s*TJ/g)) {
        if (name) font = fonts.get(name) || new Map();
        const shown = hex ?? (arr ? [...arr.matchAll(/<([0-9A-Fa-f]*)>/g)].map((x) => x[1]).join('') : '');
        for (const g of shown.match(/..../g) || []) line += font.get(g.toUpperCase()) ?? '';
      }
      lines.push(line);
    }
  }
  return lines.join('\n');
}
