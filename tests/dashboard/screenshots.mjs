#!/usr/bin/env node
// The screenshots of docs/dashboard.md, taken from the real daemon in Debian's Chromium:
//
//   node tests/dashboard/screenshots.mjs --daemon build/bin/somaplan-daemon \
//        --dashboard build/dashboard --node-modules build/dashboard-stage/node_modules --out docs/img
//
// (tools/dashboard-screenshots.sh builds what it needs and runs this.) Writes
// dashboard-player-step{2,4,7}.png, dashboard-no-plan.png, dashboard-narrow.png, and for the
// job page's later features dashboard-advice-offer.png (a no-plan figure that advice makes
// buildable), dashboard-advised-layout.png (the job planned with it) and, with --adept-sim,
// dashboard-trace.png (the cube's plan playing the simulator's motion trace).
import {createRequire} from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import {execFileSync} from 'node:child_process';
import {Daemon, launchBrowser, sleep} from './harness.mjs';

function args() {
  const a = {chromium: process.env.SOMAPLAN_CHROMIUM || '/usr/bin/chromium'};
  const v = process.argv.slice(2);
  for (let i = 0; i < v.length; i += 2) a[v[i].slice(2).replace(/-(.)/g, (_, c) => c.toUpperCase())] = v[i + 1];
  for (const k of ['daemon', 'dashboard', 'nodeModules', 'out']) if (!a[k]) throw new Error(`missing --${k}`);
  return a;
}

async function waitJob(daemon, id) {
  for (let t = 0; t < 600; t++) {
    const j = (await daemon.api('GET', `/v1/jobs/${id}`)).json;
    if (!['queued', 'running'].includes(j.state)) return j;
    await sleep(100);
  }
  throw new Error(`job ${id} did not finish`);
}

async function main() {
  const a = args();
  fs.mkdirSync(a.out, {recursive: true});
  const require = createRequire(path.join(path.resolve(a.nodeModules), 'noop.js'));
  const {chromium} = require('playwright-core');
  const logs = fs.mkdtempSync(path.join(fs.realpathSync('/tmp'), 'somaplan-shots-'));
  const daemon = new Daemon(path.resolve(a.daemon), path.resolve(a.dashboard), logs);
  process.on('exit', () => { if (daemon.proc) daemon.proc.kill('SIGKILL'); });
  await daemon.start(0, ['--workers', '1']);
  const {context, userData} = await launchBrowser(chromium, a.chromium, {width: 1200, height: 860});
  const page = context.pages()[0] || await context.newPage();
  const out = (name) => path.join(a.out, name);
  try {
    const cube = (await daemon.api('POST', '/v1/jobs', {figure: 'cube', name: 'cube'})).json;
    await waitJob(daemon, cube.id);
    await daemon.api('POST', '/v1/jobs', {figure: 'cube', name: 'cube without regrasps', robot: {max_manipulations: 0}});
    const clearance = (await daemon.api('POST', '/v1/jobs', {figure: 'cube', name: 'cube, one regrasp, no push',
                                                             robot: {max_manipulations: 1, allow_last_push: false}})).json;
    await waitJob(daemon, clearance.id);
    await daemon.api('POST', '/v1/jobs', {shape_text: '.###\n.###\n.###\n\n.###\n.###\n.###\n\n.###\n.###\n.###\n',
                                          name: 'cube, moved one cell'});

    await page.goto(`${daemon.base}/#/jobs/${cube.id}`);
    const canvas = '[data-testid=plan-view]';
    await page.waitForSelector(canvas);
    const player = page.locator('section.card', {has: page.locator(canvas)});
    for (const pos of [2, 4, 7]) {
      await page.locator('[data-testid=step-slider]').fill(String(pos));
      await page.waitForSelector(`${canvas}[data-pos="${pos}"][data-settled="1"]`);
      await sleep(200);  // the journey thumbnails draw on the next frame
      await player.screenshot({path: out(`dashboard-player-step${pos}.png`)});
    }
    await page.goto(`${daemon.base}/#/jobs/${clearance.id}`);
    await page.waitForSelector('[data-testid=census]');
    await page.waitForSelector('[data-testid=target-view]');
    await sleep(300);
    await page.screenshot({path: out('dashboard-no-plan.png'), fullPage: true});

    // Presentation advice: arch has no plan with the default layout; the advice moves the zed.
    const arch = (await daemon.api('POST', '/v1/jobs', {figure: 'arch'})).json;
    await waitJob(daemon, arch.id);
    await page.goto(`${daemon.base}/#/jobs/${arch.id}`);
    await page.waitForSelector('[data-testid=advice-offer]');
    await sleep(300);
    await page.locator('section.card.census').screenshot({path: out('dashboard-advice-offer.png')});
    await page.click('[data-action=plan-advised]');
    await page.waitForFunction((id) => !location.hash.endsWith(id), arch.id);
    await page.waitForSelector('[data-testid=layout]', {timeout: 120000});
    await sleep(300);
    await page.locator('[data-testid=layout]').screenshot({path: out('dashboard-advised-layout.png')});

    // The simulator's motion trace of the cube's best plan, a third of the way through.
    if (a.adeptSim) {
      const job = (await daemon.api('GET', `/v1/jobs/${cube.id}`)).json;
      const planId = job.plans[0].id || job.plans[0];
      const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'somaplan-shots-trace-'));
      fs.writeFileSync(path.join(dir, 'cube.v2'), (await daemon.api('GET', `/v1/plans/${planId}/val2?format=module`)).text);
      let json;
      try {
        json = execFileSync(a.adeptSim, ['run', path.join(dir, 'cube.v2'), '--json'], {maxBuffer: 1 << 28});
      } catch (e) {
        json = e.stdout;
      }
      fs.writeFileSync(path.join(dir, 'cube-trace.json'), json);
      await page.goto(`${daemon.base}/#/jobs/${cube.id}`);
      await page.waitForSelector(canvas);
      await page.setInputFiles('[data-testid=trace-file]', path.join(dir, 'cube-trace.json'));
      await page.waitForSelector(`${canvas}[data-trace="1"]`);
      await page.evaluate(() => {
        const s = document.querySelector('[data-testid=trace-slider]');
        s.value = '330';
        s.dispatchEvent(new Event('input', {bubbles: true}));
      });
      await sleep(300);
      await player.screenshot({path: out('dashboard-trace.png')});
      fs.rmSync(dir, {recursive: true, force: true});
    }

    await page.setViewportSize({width: 400, height: 860});
    await page.goto(`${daemon.base}/#/`);
    await page.waitForSelector('tr.job-row');
    await sleep(500);
    await page.screenshot({path: out('dashboard-narrow.png')});
    console.log(`screenshots written to ${a.out}`);
  } finally {
    await context.close();
    await daemon.stop();
    for (const d of [userData, daemon.dataDir, logs]) fs.rmSync(d, {recursive: true, force: true});
  }
}

main().catch((e) => {
  console.error(e && e.stack ? e.stack : e);
  process.exit(1);
});
