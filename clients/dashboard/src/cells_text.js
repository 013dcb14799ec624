// Cells back to the layered text format (the reading of shape_text.js): what the submit form
// shows when a job is cloned, so that the person edits the shape as they would have typed it.
//
// cellsToLayers(cells) -> {text, moved}: one block of rows per layer from z = 0, the first row of
// a block the far side (y highest), x from 0 to the right. The text reads back as exactly these
// cells when every coordinate is >= 0; otherwise the shape is moved by moved = [dx, dy, dz] so
// that the lowest coordinate is 0 (a moved copy plans the same, answered from the cache).

export function cellsToLayers(cells) {
  const min = [0, 1, 2].map((k) => Math.min(0, ...cells.map((c) => c[k])));
  const moved = min.some((m) => m < 0) ? min.map((m) => -m) : null;
  const at = cells.map((c) => c.map((v, k) => v - min[k]));
  const max = [0, 1, 2].map((k) => Math.max(0, ...at.map((c) => c[k])));
  const filled = new Set(at.map((c) => c.join(',')));
  const blocks = [];
  for (let z = 0; z <= max[2]; z++) {
    const rows = [];
    for (let y = max[1]; y >= 0; y--) {
      let row = '';
      for (let x = 0; x <= max[0]; x++) row += filled.has(`${x},${y},${z}`) ? '#' : '.';
      rows.push(row);
    }
    blocks.push(rows.join('\n'));
  }
  return {text: blocks.join('\n\n'), moved};
}
