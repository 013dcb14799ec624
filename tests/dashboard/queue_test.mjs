// Issue 15 item 6, queue operations, in a real Chromium against the real daemon (run.mjs
// --suite queue_test.mjs; the daemon has one worker): the workers panel, selecting rows and
// cancelling them at once, resubmit, clone with edits, the last hour's figures, and the list
// page's accessibility and narrow layout with all of it on screen. Every figure the page shows
// is read back through the API.
import path from 'node:path';
import {assert, equal, until, waitState, setText, axeSerious, sideOverflow, SLOW_JOB} from './checks.mjs';
import {cellsToLayers} from '../../clients/dashboard/src/cells_text.js';
import {parseLayers} from '../../clients/dashboard/src/shape_text.js';

// Bedlam over a complete search: tens of seconds on the one worker, so what comes after waits
// in the queue. Each case that starts it cancels it.
const FINISHED = ['succeeded', 'no_plan', 'bored', 'failed', 'cancelled'];

const key = (cells) => cells.map((c) => c.join(',')).sort().join(' ');
const rowState = (page, id) =>
  page.locator(`tr.job-row[data-id="${id}"]`).getAttribute('data-state', {timeout: 1000}).catch(() => null);

async function home(env) {
  const {page, daemon} = env;
  await page.goto(`${daemon.base}/#/`);
  await page.waitForSelector('[data-testid=jobs]');
}

async function startSlow(env) {
  const r = await env.daemon.api('POST', '/v1/jobs', SLOW_JOB);
  assert(r.status === 202 || r.status === 200, `slow job accepted (${r.text})`);
  await waitState(env.daemon, r.json.id, ['running']);
  return r.json.id;
}

async function stopSlow(env, id) {
  await env.daemon.api('DELETE', `/v1/jobs/${id}`);
  await waitState(env.daemon, id, FINISHED, 60000);
}

// A job the page can clone: the cube moved two cells along x, named, two plans wanted.
const MOVED_CUBE = (() => {
  const cells = [];
  for (let x = 0; x < 3; x++) for (let y = 0; y < 3; y++) for (let z = 0; z < 3; z++) cells.push([x + 2, y, z]);
  return {shape: {cells}, name: 'lab cube', options: {best_k: 2}};
})();

export const tests = [
  {
    name: 'cells written as layers read back as the same cells',
    async run() {
      const shapes = [MOVED_CUBE.shape.cells,
                      [[0, 0, 0], [1, 0, 0], [1, 1, 0], [1, 1, 1]],
                      [[0, 4, 0], [0, 3, 0], [0, 2, 0], [1, 2, 0]]];
      for (const cells of shapes) {
        const {text, moved} = cellsToLayers(cells);
        equal(moved, null, 'no move for coordinates >= 0');
        const back = parseLayers(text);
        equal(back.errors.length, 0, `parses (${JSON.stringify(back.errors)})`);
        equal(key(back.cells), key(cells), `the same cells from\n${text}`);
      }
      const {text, moved} = cellsToLayers([[-1, 0, 0], [0, 0, 0], [0, -2, 0], [0, -1, 0]]);
      equal(JSON.stringify(moved), '[1,2,0]', 'a negative coordinate moves the shape');
      equal(key(parseLayers(text).cells), key([[0, 2, 0], [1, 2, 0], [1, 0, 0], [1, 1, 0]]), 'moved cells');
    },
  },
  {
    name: 'the workers panel shows the running job on its worker',
    timeoutMs: 60000,
    async run(env) {
      const {page, daemon, shared} = env;
      await home(env);
      await until('an idle worker shown', async () =>
        (await page.locator('[data-testid=workers] li.worker.idle').count()) === 1, 10000);
      shared.slow = await startSlow(env);
      const slot = page.locator(`[data-testid=workers] li.worker[data-job="${shared.slow}"]`);
      await slot.waitFor({timeout: 10000});
      equal(await slot.locator('[data-testid=worker-job]').textContent(), shared.slow, 'the job id on the worker');
      const w = (await daemon.api('GET', '/v1/workers')).json;
      equal(w.workers[0].job && w.workers[0].job.id, shared.slow, 'GET /v1/workers agrees');
      equal(await slot.getAttribute('data-slot'), '0', 'on worker 0, the only one');
      assert(/slow box of ells/.test(await slot.textContent()), 'the job named');
      assert(/since \d\d:\d\d:\d\d/.test(await slot.textContent()), `since when (${await slot.textContent()})`);
      await page.screenshot({path: path.join(env.out, 'workers-busy.png')});
    },
  },
  {
    name: 'select two queued jobs and cancel both at once',
    timeoutMs: 60000,
    async run(env) {
      const {page, daemon, shared} = env;
      assert(shared.slow, 'needs the slow job running');
      const ids = [];
      for (const k of [2, 3]) {
        const r = await daemon.api('POST', '/v1/jobs', {figure: 'cube', options: {best_k: k}});
        equal(r.status, 202, `queued behind the slow job (${r.text})`);
        ids.push(r.json.id);
      }
      shared.bulk = ids;
      await home(env);
      for (const id of ids) {
        await until(`job ${id} queued in the list`, async () => (await rowState(page, id)) === 'queued', 10000);
        await page.locator(`tr.job-row[data-id="${id}"] input[data-action=select]`).check();
      }
      await until('2 selected', async () => (await page.textContent('[data-testid=bulk-count]')) === '2 selected', 5000);
      assert(page.url().endsWith('#/'), 'ticking a box does not open the job');
      await page.screenshot({path: path.join(env.out, 'bulk-selected.png')});
      await page.click('[data-testid=bulk-cancel]');
      for (const id of ids)
        await until(`job ${id} cancelled in the list`, async () => (await rowState(page, id)) === 'cancelled', 10000);
      for (const id of ids)
        equal((await daemon.api('GET', `/v1/jobs/${id}`)).json.state, 'cancelled', `the daemon has ${id} cancelled`);
      equal((await daemon.api('GET', `/v1/jobs/${shared.slow}`)).json.state, 'running', 'the job not selected runs on');
      assert(await page.locator('.bulk').isHidden(), 'the selection is cleared');
      assert(/2 cancelled/.test(await page.textContent('.toast')), `the toast says so (${await page.textContent('.toast')})`);
    },
  },
  {
    name: 'resubmit a cancelled job: a new job with the same request',
    timeoutMs: 60000,
    async run(env) {
      const {page, daemon, shared} = env;
      assert(shared.bulk, 'needs the cancelled jobs');
      await stopSlow(env, shared.slow);
      const old = shared.bulk[0];
      await home(env);
      await page.locator(`tr.job-row[data-id="${old}"] button[data-action=resubmit]`).click();
      const toast = await until('the toast names the new job', async () => {
        const t = await page.textContent('.toast');
        return /Resubmitted as job (j_[0-9a-f]{16})/.exec(t);
      }, 10000);
      const id = toast[1];
      assert(id !== old, 'a new job');
      const job = await waitState(daemon, id, FINISHED);
      equal(job.state, 'succeeded', 'it runs');
      equal(job.request.options.best_k, 2, 'with the same request');
      equal(job.name, 'cube', 'and the same name');
      await until('the new job in the list', async () => (await rowState(page, id)) === 'succeeded', 10000);
    },
  },
  {
    name: 'clone with edits: the form holds the request, and the edit makes a new job',
    timeoutMs: 90000,
    async run(env) {
      const {page, daemon} = env;
      // A library figure clones into the figure tab.
      const cube = await daemon.api('POST', '/v1/jobs', {figure: 'cube'});
      await waitState(daemon, cube.json.id, FINISHED);
      await page.goto(`${daemon.base}/#/clone/${cube.json.id}`);
      await page.waitForSelector('[data-testid=clone-note]:visible');
      equal(await page.getAttribute('button.tab[data-mode=figure]', 'aria-selected'), 'true', 'the figure tab');
      await until('the cube chosen', async () => (await page.inputValue('#figure')) === 'cube', 10000);
      equal(await page.inputValue('#extra'), '', 'nothing else to say');

      // Any other shape clones into the layers tab, the rest of the request as the extra JSON.
      const a = await daemon.api('POST', '/v1/jobs', MOVED_CUBE);
      assert(a.status === 202 || a.status === 200, `accepted (${a.text})`);
      await waitState(daemon, a.json.id, FINISHED);
      await home(env);
      await page.locator(`tr.job-row[data-id="${a.json.id}"] button[data-action=clone]`).click();
      await page.waitForSelector('[data-testid=clone-note]:visible');
      equal(page.url().split('#')[1], `/clone/${a.json.id}`, 'the clone has its own address');
      equal(await page.getAttribute('button.tab[data-mode=layers]', 'aria-selected'), 'true', 'the layers tab');
      const text = await page.inputValue('#layers');
      equal(key(parseLayers(text).cells), key(MOVED_CUBE.shape.cells), 'the layers are the job\'s cells');
      const extra = JSON.parse(await page.inputValue('#extra'));
      equal(JSON.stringify(extra), JSON.stringify({name: 'lab cube', options: {best_k: 2}}), 'the rest of the request');

      // Unedited, it is the same request: the daemon answers with the job itself.
      await page.click('[data-testid=submit]');
      const same = page.locator('[data-testid=submitted-link]');
      await same.waitFor({timeout: 10000});
      equal(await same.textContent(), a.json.id, 'unedited: the same job');
      assert(/existing/.test(await page.textContent('.submit-result')), 'said to exist');

      // Edited: a new job with the edit.
      await setText(page, '#extra', JSON.stringify({name: 'lab cube', options: {best_k: 3}}));
      await page.click('[data-testid=submit]');
      const id = await until('a new job submitted', async () => {
        const t = await page.locator('[data-testid=submitted-link]').textContent({timeout: 1000});
        return t && t !== a.json.id ? t : null;
      }, 10000);
      const job = (await daemon.api('GET', `/v1/jobs/${id}`)).json;
      equal(job.request.options.best_k, 3, 'the edit is in the new job');
      equal(job.name, 'lab cube', 'the name kept');
      equal(key(job.request.target.cells), key(MOVED_CUBE.shape.cells), 'the shape kept');
      await page.screenshot({path: path.join(env.out, 'clone.png'), fullPage: true});
    },
  },
  {
    name: 'the last hour: the panel shows what GET /v1/stats says',
    timeoutMs: 30000,
    async run(env) {
      const {page, daemon} = env;
      await home(env);
      await page.waitForSelector('[data-testid=hour-finished]');
      const seen = await until('the panel and the API agree', async () => {
        const w = (await daemon.api('GET', '/v1/stats')).json.window;
        const shown = await page.textContent('[data-testid=hour-finished]');
        const label = await page.getAttribute('[data-testid=throughput-bars]', 'aria-label');
        const sum = w.throughput.finished.reduce((x, y) => x + y, 0);
        return shown === String(w.finished_total) && label.includes(`${sum} in all`) ? w : null;
      }, 10000);
      assert(seen.finished_total >= 6, `the jobs of this suite finished in the hour (${seen.finished_total})`);
      equal(await page.locator('[data-testid=throughput-bars] rect').count(),
            seen.throughput.finished.filter((n) => n > 0).length, 'one bar per minute with a finished job');
      assert(/ \/ /.test(await page.textContent('[data-testid=hour-run]')), 'planning p50 / p95 shown');
    },
  },
  {
    name: 'the list page with the queue panels: axe-core clean, no side scroll at 400 px',
    timeoutMs: 90000,
    async run(env) {
      const {page, daemon} = env;
      const slow = await startSlow(env);
      const queued = await daemon.api('POST', '/v1/jobs', {figure: 'cube', options: {best_k: 5}});
      equal(queued.status, 202, 'one queued');
      const size = page.viewportSize();
      try {
        for (const width of [size.width, 400]) {
          await page.setViewportSize({width, height: 900});
          await home(env);
          await page.waitForSelector(`[data-testid=workers] li.worker[data-job="${slow}"]`);
          await page.waitForSelector('[data-testid=hour-finished]');
          await until('the queued row', async () => (await rowState(page, queued.json.id)) === 'queued', 10000);
          await page.locator(`tr.job-row[data-id="${queued.json.id}"] input[data-action=select]`).check();
          await page.waitForSelector('.bulk:visible');
          await page.waitForTimeout(300);
          const found = await axeSerious(env);
          equal(found.length, 0, `axe at ${width} px:\n  ${found.join('\n  ')}`);
          const w = await sideOverflow(page);
          assert(w.scroll <= w.inner, `${width} px: no horizontal scroll (scrollWidth ${w.scroll} > ${w.inner}; ${w.wide.join(', ')})`);
          equal(w.wide.length, 0, `${width} px: nothing cut off at the right (${w.wide.join(', ')})`);
          await page.screenshot({path: path.join(env.out, `queue-${width}.png`), fullPage: true});
        }
      } finally {
        await page.setViewportSize(size);
        await daemon.api('POST', '/v1/jobs:cancel', {ids: [queued.json.id, slow]});
        await waitState(daemon, slow, FINISHED, 60000);
      }
    },
  },
];
