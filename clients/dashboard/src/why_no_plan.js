// Why a job ended without a plan, in one sentence, from what the daemon kept of the planner's
// run (job.outcome, docs/api.md) and the robot it planned for (job.request.robot).
//
// The sentence follows the planner's order of work: first the solution finder (no solution, or
// none that uses only orientations a regrasp reaches), then each solution's assembly verdict
// (failures by reason, RULES.md 3-7), then the checks after it (plans refused). `reason` names
// the case for the page and its tests; `limits` are the robot settings that decided it.

const plural = (n, one, many = `${one}s`) => `${Number(n).toLocaleString('en-US')} ${n === 1 ? one : many}`;

// The planner's failure reasons (assembly.h Failure) in words, as "in every solution ...".
export const FAILURE_WORDS = {
  finger_clearance: 'every order has a part with no room for the fingers beside it',
  gripper_clearance: 'every order has a part whose gripper would come down onto the parts placed',
  path: 'every order leaves a cell above a part still to be put',
  support: 'no order supports every part',
  regrasp_impossible: 'a part cannot be turned into its final orientation',
  pad_cycle: 'parts interlock along an axis (no pad order works)',
  bored: 'the budget ran out',
};

const GROUP = {finger_clearance: 'clearance', gripper_clearance: 'clearance', path: 'path',
               support: 'support', regrasp_impossible: 'orientation', pad_cycle: 'pad_cycle',
               bored: 'bored'};

export function whyNoPlan(job) {
  const o = job.outcome || {};
  const robot = (job.request && job.request.robot) || {};
  const m = robot.max_manipulations;
  const regrasps = typeof m === 'number' ? (m === 0 ? 'no regrasp' : `at most ${plural(m, 'regrasp')} per part`)
                                         : 'the regrasps allowed';
  const tilt = robot.allow_tilt === false ? ', without tilting the wrist' : '';
  const examined = o.solutions_examined || 0;
  const unreachable = o.placements_unreachable || 0;
  const failures = Object.entries(o.failures || {}).filter(([k, n]) => k !== 'none' && n > 0)
      .sort((a, b) => b[1] - a[1]);

  if (job.state === 'cancelled')
    return {reason: 'cancelled', sentence: 'The job was cancelled before it found a plan.', limits: []};
  if (job.state === 'failed') {
    const e = job.error && (job.error.message || job.error);
    return {reason: 'failed', sentence: `The job failed${e ? `: ${e}` : '.'}`, limits: []};
  }
  if (job.state === 'bored') {
    return {
      reason: 'bored',
      sentence: `The search stopped before a verdict: ${plural(o.solutions_bored || 0, 'solution')} ran out of ` +
                `${robot.solution_budget_s ?? '?'} s each, or the job passed its ${robot.job_deadline_s ?? '?'} s ` +
                'deadline. No plan was found, but none is proven impossible.',
      limits: ['solution_budget_s', 'job_deadline_s'],
    };
  }
  // no_plan: the search was complete.
  if (examined === 0 && unreachable === 0)
    return {reason: 'no_solution',
            sentence: 'No solution exists: these parts cannot fill this target in any way.', limits: []};
  if (examined === 0)
    return {
      reason: 'orientation',
      sentence: `Every solution needs an orientation no regrasp reaches: ${plural(unreachable, 'placement')} of ` +
                `the parts cannot be reached with ${regrasps}${tilt}, and without them the parts fill the ` +
                'target in no way.',
      limits: ['max_manipulations', 'allow_tilt'],
    };
  if (!failures.length) {
    const refused = (o.plans_rejected || 0) + (o.wrist_refused || 0);
    return {
      reason: 'refused',
      sentence: `Every plan found was refused afterwards: ${plural(o.plans_rejected || 0, 'plan')} by the plan ` +
                `checker, ${plural(o.wrist_refused || 0, 'plan')} by the wrist's roll range` +
                (refused ? '.' : ' (no counts kept).'),
      limits: ['wrist_roll_min_deg', 'wrist_roll_max_deg'],
    };
  }
  const [top, n] = failures[0];
  const group = GROUP[top] || top;
  const all = n === examined ? `all ${plural(examined, 'solution')}` : `${plural(n, 'solution')} of ${examined.toLocaleString('en-US')}`;
  const lead = {
    clearance: 'Clearance fails for every order',
    orientation: 'Some part cannot be turned into its final orientation',
    path: 'Every order blocks a part',
    support: 'No order supports every part',
    pad_cycle: 'The parts interlock',
    bored: 'The budget ran out',
  }[group] || 'No solution can be assembled';
  const limits = {
    clearance: ['grip_depth_cubits', 'finger_spring_cubits', 'allow_last_push', 'max_manipulations'],
    orientation: ['max_manipulations', 'allow_tilt'],
    path: ['allow_last_push'],
    support: [],
    pad_cycle: ['pad_cubits'],
  }[group] || [];
  const rest = failures.length > 1 ? ` The others: ${failures.slice(1).map(([k, c]) =>
      `${plural(c, 'solution')} because ${FAILURE_WORDS[k] || k.replace(/_/g, ' ')}`).join('; ')}.` : '';
  return {
    reason: group,
    sentence: `${lead}: in ${all}, ${FAILURE_WORDS[top] || top.replace(/_/g, ' ')}, with ${regrasps}${tilt}.${rest}`,
    limits,
  };
}

// The robot settings named in the card, in words.
export const LIMIT_WORDS = {
  max_manipulations: 'regrasps per part, at most',
  allow_tilt: 'wrist may tilt ±90°',
  allow_last_push: 'last part may be pushed in',
  grip_depth_cubits: 'grip depth (cubits)',
  finger_spring_cubits: 'finger spring-out (cubits)',
  pad_cubits: 'spacing pad (cubits)',
  wrist_roll_min_deg: 'wrist roll from (°)',
  wrist_roll_max_deg: 'wrist roll to (°)',
  solution_budget_s: 'budget per solution (s)',
  job_deadline_s: 'job deadline (s)',
};
