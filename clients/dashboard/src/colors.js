// One colour per part, the same on every view, so a part is recognised at a glance. The seven
// Soma parts have fixed colours. Other part sets (Bedlam has 13 parts) take the colours of one
// palette in the order the parts first appear (a plan's steps), so up to 13 parts never share a
// colour; a name seen outside any plan falls back to a hash of the name.
//
// The palette is Okabe and Ito's colour-blind-safe set, extended with Paul Tol's muted colours:
// neighbours differ in lightness as well as hue, so deuteranopes still tell them apart.

const SOMA = {
  vee: '#e0a100',
  ell: '#2f72d0',
  tee: '#d23a4f',
  zed: '#2e9d4e',
  fork3: '#8a55c6',
  left: '#ef7b24',
  right: '#17a0a6',
};
export const PALETTE = ['#0072b2', '#e69f00', '#009e73', '#cc79a7', '#56b4e9', '#d55e00', '#f0e442',
                        '#882255', '#44aa99', '#999933', '#aa4499', '#332288', '#ddcc77'];

export function partColor(name) {
  if (SOMA[name]) return SOMA[name];
  let h = 0;
  for (const ch of String(name)) h = (h * 31 + ch.charCodeAt(0)) >>> 0;
  return PALETTE[h % PALETTE.length];
}

// name -> colour for the parts of one plan: the Soma colours where they apply, else the palette
// in order of appearance (distinct for up to PALETTE.length parts).
export function partColors(names) {
  const out = new Map();
  const soma = names.every((n) => SOMA[n]);
  let next = 0;
  for (const n of names) {
    if (out.has(n)) continue;
    out.set(n, soma ? SOMA[n] : PALETTE[next++ % PALETTE.length]);
  }
  return (n) => out.get(n) || partColor(n);
}

export const TARGET_COLOR = '#9aa7b8';

// '#rrggbb' scaled towards black (f < 1) or white (f > 1), for the shaded faces of the 2D view.
export function shade(hex, f) {
  const n = parseInt(hex.slice(1), 16);
  const ch = [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((v) =>
      Math.round(f <= 1 ? v * f : v + (255 - v) * (f - 1)));
  return `rgb(${ch[0]},${ch[1]},${ch[2]})`;
}

// '#rrggbb' mixed with white by share w (0: the colour, 1: white), as '#rrggbb': the parts
// already placed, faded so that the arriving one stands out.
export function fade(hex, w) {
  const n = parseInt(hex.slice(1), 16);
  const ch = [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((v) => Math.round(v + (255 - v) * w));
  return `#${ch.map((v) => v.toString(16).padStart(2, '0')).join('')}`;
}
