// Checks the browser suites share (queue_test.mjs, job_page_test.mjs; dashboard_test.mjs has its own copies of the
// first ones): assertions, waiting, typing as a paste, axe-core, and the no-side-scroll check.
import fs from 'node:fs';
import path from 'node:path';

// A job that keeps its worker busy for minutes: the 4x4x4 box filled with 16 identical
// L-tetracubes, complete search (millions of solutions; it publishes a plan within seconds and
// runs on to its deadline). The Bedlam cube served here until its complete search came down to
// seconds (issue 13): then a test's "running" job could end before the test cancelled it.
export const SLOW_JOB = (() => {
  const cells = [];
  for (let x = 0; x < 4; x++) for (let y = 0; y < 4; y++) for (let z = 0; z < 4; z++) cells.push([x, y, z]);
  const parts = {};
  for (let i = 1; i <= 16; i++) parts[`ell${i}`] = [[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]];
  return {shape: {cells}, name: 'slow box of ells', parts: {parts}, options: {boredom: false}};
})();

export function assert(cond, msg) {
  if (!cond) throw new Error(`assertion failed: ${msg}`);
}

export function equal(a, b, msg) {
  if (a !== b) throw new Error(`${msg}: expected ${JSON.stringify(b)}, got ${JSON.stringify(a)}`);
}

// Polls f until it returns something truthy (returned), or throws after ms.
export async function until(what, f, ms = 20000, every = 100) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < ms) {
    try {
      last = await f();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await new Promise((r) => setTimeout(r, every));
  }
  throw new Error(`timed out waiting for ${what} (last: ${last && last.message ? last.message : last})`);
}

export async function waitState(daemon, id, states, ms = 30000) {
  return until(`job ${id} in ${states}`, async () => {
    const j = (await daemon.api('GET', `/v1/jobs/${id}`)).json;
    return states.includes(j.state) ? j : null;
  }, ms, 200);
}

// A text typed as a paste would: the value set and one input event (see dashboard_test.mjs on
// why not Playwright's fill under software GL).
export async function setText(page, selector, text) {
  await page.focus(selector);
  await page.evaluate(([sel, t]) => {
    const el = document.querySelector(sel);
    el.value = t;
    el.dispatchEvent(new Event('input', {bubbles: true}));
  }, [selector, text]);
}

// axe-core in the page: violations of impact serious or critical, as "rule: target" lines.
export async function axeSerious(env) {
  const {page} = env;
  if (!(await page.evaluate(() => typeof window.axe !== 'undefined')))
    await page.addScriptTag({content: fs.readFileSync(path.join(env.nodeModules, 'axe-core', 'axe.min.js'), 'utf8')});
  const result = await page.evaluate(async () => {
    const r = await window.axe.run(document, {resultTypes: ['violations']});
    return r.violations.map((v) => ({id: v.id, impact: v.impact, help: v.help,
                                     nodes: v.nodes.map((n) => n.target.join(' ')).slice(0, 3)}));
  });
  return result.filter((v) => v.impact === 'serious' || v.impact === 'critical')
      .map((v) => `${v.id} (${v.impact}: ${v.help}) at ${v.nodes.join(', ')}`);
}

// The page's width against the window's, and the first elements past the right edge (inside a
// box that scrolls by itself, like the VAL II program, lines may be wider; what a closed
// <details> holds is not shown, though Chromium lays it out: the header's token field).
export async function sideOverflow(page) {
  return page.evaluate(() => ({
    scroll: document.documentElement.scrollWidth, inner: window.innerWidth,
    wide: [...document.querySelectorAll('body *')].filter((e) => !e.closest('pre') &&
        !e.closest('details:not([open]) > :not(summary)') &&
        e.getBoundingClientRect().right > window.innerWidth + 1)
        .slice(0, 3).map((e) => `${e.tagName.toLowerCase()}.${e.className.baseVal ?? e.className}`)}));
}
