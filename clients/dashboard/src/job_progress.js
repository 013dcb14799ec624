// What the job page says of a running job's progress and of a plan's cost, as plain functions.

// The engine's estimate of the share of the work done (progress.work_fraction, docs/api.md):
// a number in 0..1, or null when the engine cannot tell (or does not say).
export function workFraction(job) {
  const f = job && job.progress ? job.progress.work_fraction : undefined;
  if (typeof f !== 'number' || !Number.isFinite(f)) return null;
  return Math.min(1, Math.max(0, f));
}

const count = (n, one) => `${n} ${n === 1 ? one : `${one}${one.endsWith('sh') ? 'es' : 's'}`}`;

// A plan's cost in the order the planner ranks plans: regrasps, then pushes (and pads, should
// the stats ever carry them). stats: a plan's "stats" (plan-format.md).
export function planCost(stats) {
  if (!stats) return '';
  const parts = [];
  if (typeof stats.manipulations === 'number') parts.push(count(stats.manipulations, 'regrasp'));
  if (typeof stats.pushes === 'number') parts.push(count(stats.pushes, 'push'));
  if (typeof stats.pads === 'number') parts.push(count(stats.pads, 'pad'));
  return parts.join(', ');
}
