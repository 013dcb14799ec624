// One job: its state while it runs, then the plan player and the VAL II program when it
// succeeded, or the census counters and failure reasons when no plan came out.

import {api, ApiError} from './api.js';
import {h, clear, clock, duration, number} from './dom.js';
import {stateBadge, jobTitle, progressLine} from './jobs_view.js';
import {PlanPlayer} from './plan_player.js';
import {createView} from './view3d.js';
import {TARGET_COLOR} from './colors.js';

const TERMINAL = new Set(['succeeded', 'no_plan', 'bored', 'failed', 'cancelled']);

// A flat key/value table of an object's scalar fields (nested objects one level down, dotted).
function kvTable(obj, testid) {
  const rows = [];
  const walk = (o, prefix) => {
    for (const [k, v] of Object.entries(o || {})) {
      const name = prefix ? `${prefix}.${k}` : k;
      if (v && typeof v === 'object' && !Array.isArray(v)) walk(v, name);
      else if (!Array.isArray(v)) rows.push([name, v]);
    }
  };
  walk(obj, '');
  if (!rows.length) return null;
  return h('table.kv', {dataset: {testid}},
           h('tbody', rows.map(([k, v]) => h('tr', h('th', k.replace(/_/g, ' ')),
                                              h('td', typeof v === 'number' ? number(v) : String(v))))));
}

function plansOf(body) {
  const list = Array.isArray(body) ? body : (body && body.plans) || [];
  return list.map((p) => (typeof p === 'string' ? {id: p} : p));
}

// Where the job's census and failure reasons live in its JSON.
function censusOf(job) {
  if (job.census || (job.result && job.result.census)) return job.census || job.result.census;
  // The daemon's outcome: what the planner examined and refused (docs/api.md).
  const o = job.outcome;
  if (!o) return null;
  const {failures, ...counters} = o;
  return counters;
}
function failuresOf(job) {
  return job.failures || (job.outcome && job.outcome.failures) || job.reasons ||
         (job.result && (job.result.failures || job.result.reasons)) || null;
}

export class JobView {
  constructor(app, id) {
    this.app = app;
    this.id = id;
    this.job = null;
    this.planId = null;
    this.player = null;
    this.targetView = null;
    this.head = h('div.job-head');
    this.info = h('div.job-info');
    this.body = h('div.job-body');
    this.el = h('div.job', {dataset: {testid: 'job-view'}},
        h('a.back', {href: '#/'}, '← All jobs'),
        this.head, this.info, this.body);
  }

  async refresh() {
    // Once the plan is shown nothing changes: the job is terminal; stop asking.
    if (this.job && TERMINAL.has(this.job.state) && this.loaded) return;
    let job;
    try {
      job = await api.job(this.id);
    } catch (e) {
      if (e instanceof ApiError && e.status === 404) {
        clear(this.head).append(h('h2', `No job ${this.id}`));
        clear(this.info).append(h('div.error-box', e.message));
        this.loaded = true;
        return;
      }
      throw e;
    }
    this.job = job;
    this.renderHead();
    this.renderInfo();
    if (TERMINAL.has(job.state)) {
      await this.loadResult();
      this.loaded = true;
    } else {
      this.showTarget();
    }
  }

  renderHead() {
    const j = this.job;
    const active = j.state === 'queued' || j.state === 'running';
    clear(this.head).append(...[
        h('h2', 'Job ', h('span.mono', String(j.id)), ' ', stateBadge(j.state)),
        h('div.dim', [this.targetName || jobTitle(j), j.stage ? `stage: ${j.stage}` : '', progressLine(j)].filter(Boolean).join(' · ')),
        active ? h('button.danger', {dataset: {action: 'cancel'}, onclick: async (e) => {
          e.target.disabled = true;
          try { await api.cancel(j.id); } catch (err) { this.app.toast(`Cancel failed: ${err.message}`); }
          this.app.refreshNow();
        }}, 'Cancel job') : null].filter(Boolean));
  }

  renderInfo() {
    const j = this.job;
    clear(this.info);
    const blocks = [];
    const times = {};
    const order = ['created_at', 'started_at', 'finished_at', 'queued_s', 'planning_s', 'total_s'];
    const keys = Object.keys(j.timings || {}).sort((a, b) =>
        (order.indexOf(a) + 1 || 99) - (order.indexOf(b) + 1 || 99));
    for (const k of keys) {
      const v = j.timings[k];
      if (v === null || v === undefined) continue;
      times[k.replace(/_at$/, '').replace(/_s$/, '')] =
          typeof v === 'number' && /_s$/.test(k) ? duration(v) : (/_at$/.test(k) ? clock(v) : v);
    }
    const t = kvTable(times, 'timings');
    if (t) blocks.push(h('div.block', h('h3', 'Timings'), t));
    const p = kvTable(j.progress, 'progress');
    if (p) blocks.push(h('div.block', h('h3', 'Progress'), p));
    const notes = [];
    if (j.source_job)
      notes.push(h('div', 'Answered from the cache: the plans of job ',
                   h('a', {href: `#/jobs/${encodeURIComponent(j.source_job)}`}, String(j.source_job)),
                   ', moved onto this target.'));
    if (j.attempts > 1) notes.push(h('div', `Attempt ${j.attempts} (requeued after a restart or a lost lease).`));
    if (j.cancel_requested && !TERMINAL.has(j.state)) notes.push(h('div', 'Cancel requested; stopping…'));
    if (notes.length) blocks.push(h('div.block', h('h3', 'Notes'), notes));
    if (j.error) {
      const e = typeof j.error === 'string' ? {message: j.error} : j.error;
      const where = (e.details && e.details.where) || e.where;
      blocks.push(h('div.block.error-box', {dataset: {testid: 'job-error'}}, h('h3', 'Error'),
                    h('div', e.message || JSON.stringify(e)),
                    where ? h('div.error-where', `at ${where}`) : null));
    }
    this.info.append(...blocks);
  }

  // The target before any plan exists, from the job itself (when the daemon returns its cells).
  showTarget() {
    const cells = (this.job.shape && this.job.shape.cells) || (this.job.target && this.job.target.cells);
    if (!cells || this.targetView) return;
    const canvas = h('canvas.stage', {dataset: {testid: 'target-view'}});
    clear(this.body).append(h('section.card', h('h3', 'Target'), canvas));
    this.targetView = createView(canvas);
    this.targetView.setScene({bodies: [{cells, color: TARGET_COLOR}]});
  }

  async loadResult() {
    const j = this.job;
    // A bored or cancelled job keeps the plans it found before it stopped (docs/api.md).
    if (j.state === 'succeeded' || (Array.isArray(j.plans) && j.plans.length)) {
      let ids = Array.isArray(j.plans) ? j.plans.map((p) => p.id || p) : [];
      if (!ids.length && j.shape_hash) ids = plansOf(await api.shapePlans(j.shape_hash)).map((p) => p.id);
      if (!ids.length) {
        clear(this.body).append(h('div.note', 'The job succeeded but no plan is listed for it.'));
        return;
      }
      this.planIds = ids;
      await this.openPlan(ids[0]);
    } else {
      this.showNoPlan();
    }
  }

  // Plans come best first; a job asked for several (best_k) can show each.
  async openPlan(id) {
    const body = await api.plan(id);
    this.showPlan(id, body.plan && body.plan.steps ? body.plan : body);  // bare plan or {id, plan}
  }

  showPlan(id, plan) {
    if (this.targetView) { this.targetView.dispose(); this.targetView = null; }
    if (this.player) this.player.destroy();
    this.player = new PlanPlayer(plan);
    if (plan.target && plan.target.name) {
      this.targetName = plan.target.name;  // the job view has no name; the plan carries it
      this.renderHead();
    }
    const pre = h('pre.val2', {dataset: {testid: 'val2'}}, 'loading…');
    const stats = plan.stats ? h('div.dim', `${plan.steps.length} parts · ${plan.stats.manipulations} regrasps · ` +
                                             `${plan.stats.pushes} push · solution #${plan.stats.solution_index}`) : null;
    const ids = this.planIds || [id];
    const chooser = ids.length > 1 ? h('div.filters', {dataset: {testid: 'plan-chooser'}}, ids.map((p, i) =>
        h(`button.chip${p === id ? '.on' : ''}`, {type: 'button', title: p, onclick: () => this.openPlan(p)},
          i === 0 ? 'best' : `#${i + 1}`))) : null;
    clear(this.body).append(
        h('section.card', h('div.card-head', h('h3', 'Plan ', h('span.mono.dim', String(id))), chooser, stats),
          this.player.el),
        h('section.card', h('div.card-head', h('h3', 'VAL II program'),
          h('div.buttons',
            h('button', {type: 'button', dataset: {action: 'download-val2'},
                         onclick: () => this.download(id, '')}, 'Download .v2'),
            h('button', {type: 'button', dataset: {action: 'download-module'},
                         onclick: () => this.download(id, 'module')}, 'Download module'))),
          pre));
    api.val2(id).then((text) => { pre.textContent = text; },
                      (e) => { pre.textContent = `No program: ${e.message}`; });
  }

  async download(id, format) {
    try {
      const text = await api.val2(id, format);
      const a = h('a', {href: URL.createObjectURL(new Blob([text], {type: 'text/plain'})),
                        download: `somaplan-${id}${format ? '-' + format : ''}.v2`});
      document.body.append(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(a.href), 10000);
    } catch (e) {
      this.app.toast(`Download failed: ${e.message}`);
    }
  }

  showNoPlan() {
    const j = this.job;
    this.showTarget();
    const explain = {
      no_plan: 'The search was complete: no assemblable plan exists for this target with these parts and robot.',
      bored: 'The search gave up (boredom or the job deadline) before finding a plan; none is proven impossible.',
      failed: 'The job failed.',
      cancelled: 'The job was cancelled.',
    }[j.state] || '';
    const card = h('section.card.census', {dataset: {testid: 'census'}}, h('h3', 'Why there is no plan'),
                   h('p', explain),
                   j.outcome && j.outcome.reason ? h('p', {dataset: {testid: 'no-plan-reason'}}, j.outcome.reason) : null);
    const c = kvTable(censusOf(j), 'census-table');
    if (c) card.append(h('h4', 'Census'), c);
    const f = failuresOf(j);
    if (f) {
      if (Array.isArray(f))
        card.append(h('h4', 'Failure reasons'), h('ul', f.map((r) => h('li', typeof r === 'string' ? r : JSON.stringify(r)))));
      else if (kvTable(f, 'failures')) card.append(h('h4', 'Failure reasons'), kvTable(f, 'failures'));
    }
    this.body.append(card);
  }

  destroy() {
    if (this.player) this.player.destroy();
    if (this.targetView) this.targetView.dispose();
  }
}
