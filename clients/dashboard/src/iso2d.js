// A canvas-2D isometric painter for scenes (scene.js): the fallback where WebGL is missing, and
// the small pose thumbnails of the plan player. Seen from (+1, -1, +1): the visible faces of a
// cube are +x, -y and +z; cubes are painted far to near, so nearer ones cover farther ones.

import {shade} from './colors.js';
import {bounds, axisVector} from './scene.js';
import {rotate} from './trace.js';

const S2 = Math.SQRT2, S6 = Math.sqrt(6);
// Screen coordinates (right, down) of a point, before scaling.
function project([x, y, z]) {
  return [(x + y) / S2, -(-x + y + 2 * z) / S6];
}
// The gripper's pointing direction at a grasp (plan-format.md): R(axis, tilt/90) * (0,0,-1).
export function pointing(axis, tilt) {
  if (!tilt) return [0, 0, -1];
  const s = tilt > 0 ? 1 : -1;
  return axis === 'y' ? [-s, 0, 0] : [0, s, 0];
}
// Depth along the eye direction (larger is nearer the eye).
function depth([x, y, z]) {
  return x - y + z;
}

export class Iso2DView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.scene = {bodies: []};
    this.kind = '2d';
  }

  setScene(scene) {
    this.scene = scene;
    this.render();
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const w = Math.max(1, Math.round(r.width * dpr)), h = Math.max(1, Math.round(r.height * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
    }
  }

  render() {
    this.resize();
    const {ctx, canvas, scene} = this;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, canvas.width, canvas.height);
    const {lo, hi} = bounds(scene);
    // Fit the projected bounding box (with the table's extent) into the canvas.
    const corners = [];
    for (const x of [lo[0], hi[0]]) for (const y of [lo[1], hi[1]]) for (const z of [0, hi[2]])
      corners.push(project([x, y, z]));
    const xs = corners.map((p) => p[0]), ys = corners.map((p) => p[1]);
    const minX = Math.min(...xs), maxX = Math.max(...xs), minY = Math.min(...ys), maxY = Math.max(...ys);
    const pad = 0.12;
    const k = Math.min(canvas.width * (1 - 2 * pad) / Math.max(1e-6, maxX - minX),
                       canvas.height * (1 - 2 * pad) / Math.max(1e-6, maxY - minY));
    const ox = canvas.width / 2 - k * (minX + maxX) / 2, oy = canvas.height / 2 - k * (minY + maxY) / 2;
    const P = (p) => {
      const [sx, sy] = project(p);
      return [ox + k * sx, oy + k * sy];
    };
    const poly = (pts, fill, stroke) => {
      ctx.beginPath();
      pts.forEach((p, i) => {
        const [a, b] = P(p);
        if (i === 0) ctx.moveTo(a, b);
        else ctx.lineTo(a, b);
      });
      ctx.closePath();
      if (fill) { ctx.fillStyle = fill; ctx.fill(); }
      if (stroke) { ctx.strokeStyle = stroke; ctx.stroke(); }
    };

    // The table under the shape's footprint.
    ctx.lineWidth = Math.max(1, k / 40);
    poly([[lo[0] - 0.5, lo[1] - 0.5, 0], [hi[0] + 0.5, lo[1] - 0.5, 0], [hi[0] + 0.5, hi[1] + 0.5, 0],
          [lo[0] - 0.5, hi[1] + 0.5, 0]], '#e8ebef', '#c9cfd6');

    const cubes = [];
    for (const b of scene.bodies)
      for (const c of b.cells) cubes.push({c, b});
    cubes.sort((p, q) => depth(p.c) - depth(q.c));
    const g = scene.grasp;
    for (const {c, b} of cubes) {
      const [x, y, z] = c;
      ctx.globalAlpha = b.ghost ? 1 : (b.opacity ?? 1);
      const edge = b.ghost ? b.color : shade(b.color, 0.55);
      const top = [[x, y, z + 1], [x + 1, y, z + 1], [x + 1, y + 1, z + 1], [x, y + 1, z + 1]];
      const front = [[x, y, z], [x + 1, y, z], [x + 1, y, z + 1], [x, y, z + 1]];      // -y face
      const side = [[x + 1, y, z], [x + 1, y + 1, z], [x + 1, y + 1, z + 1], [x + 1, y, z + 1]];  // +x face
      if (b.ghost) {
        ctx.setLineDash([k / 12, k / 12]);
        for (const f of [top, front, side]) poly(f, null, edge);
        ctx.setLineDash([]);
      } else {
        poly(top, shade(b.color, 1.18), edge);
        poly(front, shade(b.color, 0.9), edge);
        poly(side, shade(b.color, 0.72), edge);
      }
      if (g && g.cubie[0] === x && g.cubie[1] === y && g.cubie[2] === z) {
        // The gripped cubie: a dark ring on the top face, and the two finger faces marked.
        ctx.globalAlpha = 1;
        ctx.lineWidth = Math.max(2, k / 14);
        poly(top, null, '#111');
        const a = axisVector(g.axis);
        const face = a[0] ? side : front;
        poly(face, 'rgba(20,20,20,0.55)', '#111');
        ctx.lineWidth = Math.max(1, k / 40);
      }
    }
    ctx.globalAlpha = 1;
    if (g) this.paintWrist(g, P, k);
    if (scene.tool) {
      // A motion trace's tool point (the fallback of view3d's gripper): a stalk up from it.
      const [a, b] = [P(scene.tool.p), P([scene.tool.p[0], scene.tool.p[1], scene.tool.p[2] + 2.5])];
      ctx.strokeStyle = '#1d2733';
      ctx.lineWidth = Math.max(3, k / 6);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    }
    if (scene.arrow) {
      const [a, b] = [P(scene.arrow.from), P(scene.arrow.to)];
      ctx.strokeStyle = '#111';
      ctx.fillStyle = '#111';
      ctx.lineWidth = Math.max(2, k / 12);
      ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
      const ang = Math.atan2(b[1] - a[1], b[0] - a[0]), L = k * 0.35;
      ctx.beginPath();
      ctx.moveTo(b[0], b[1]);
      ctx.lineTo(b[0] - L * Math.cos(ang - 0.45), b[1] - L * Math.sin(ang - 0.45));
      ctx.lineTo(b[0] - L * Math.cos(ang + 0.45), b[1] - L * Math.sin(ang + 0.45));
      ctx.closePath(); ctx.fill();
    }
  }

  // A motion trace (trace.js) drawn in 2D: each part's cubies moved to their pose.
  setRig({bodies}) {
    this.rig = bodies;
  }

  setRigPose({tool, parts}) {
    const bodies = this.rig.map((b, i) => {
      const pose = parts[i];
      const cells = !pose ? b.cells : b.cells.map((c) => {
        const w = rotate(pose.q, [c[0] + 0.5, c[1] + 0.5, c[2] + 0.5]);
        return [0, 1, 2].map((j) => pose.p[j] + w[j] - 0.5);
      });
      return {cells, color: b.color};
    });
    this.setScene({bodies, tool});
  }

  // The gripper's approach at a grasp: a stalk from the wrist to the gripped cubie's face, with
  // its head at the face, along the pointing direction d = R(axis, tilt/90) * (0,0,-1)
  // (plan-format.md, "Rotations, tilts"): straight down untilted, sideways at a tilt of +-90, so
  // a tilted put or get reads in the thumbnail and not only in its title.
  paintWrist(g, P, k) {
    const d = pointing(g.axis, g.tilt || 0);
    const c = g.cubie.map((v) => v + 0.5);
    const at = (s) => P([c[0] - d[0] * s, c[1] - d[1] * s, c[2] - d[2] * s]);
    const [a, b] = [at(2.3), at(0.6)];
    const {ctx} = this;
    ctx.save();
    ctx.strokeStyle = '#1d2733';
    ctx.fillStyle = '#1d2733';
    ctx.lineWidth = Math.max(2, k / 9);
    ctx.lineCap = 'round';
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
    const ang = Math.atan2(b[1] - a[1], b[0] - a[0]), L = k * 0.32;
    ctx.beginPath();
    ctx.moveTo(b[0] + Math.cos(ang) * L * 0.4, b[1] + Math.sin(ang) * L * 0.4);
    ctx.lineTo(b[0] - L * Math.cos(ang - 0.5), b[1] - L * Math.sin(ang - 0.5));
    ctx.lineTo(b[0] - L * Math.cos(ang + 0.5), b[1] - L * Math.sin(ang + 0.5));
    ctx.closePath(); ctx.fill();
    if (g.tilt) {
      // The tilt in figures too, top left, for a reader who cannot judge the stalk's angle.
      ctx.font = `${Math.max(10, Math.round(this.canvas.height / 9))}px sans-serif`;
      ctx.textBaseline = 'top';
      ctx.fillText(`tilt ${g.tilt > 0 ? '+' : '−'}${Math.abs(g.tilt)}°`, 4, 4);
    }
    ctx.restore();
  }

  dispose() {}
}
