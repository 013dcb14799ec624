// The home page: the job list with live state, filters by state, search and sort, cancel (one
// job, or the selected ones at once), resubmit and clone; the workers and the last hour above
// it; the submit form beside.

import {api} from './api.js';
import {h, clear, clock, duration, number} from './dom.js';
import {SubmitForm} from './submit_view.js';
import {WorkersPanel} from './workers_panel.js';
import {StatsPanel} from './stats_panel.js';

export const STATES = ['queued', 'running', 'succeeded', 'no_plan', 'bored', 'failed', 'cancelled'];
const ACTIVE = new Set(['queued', 'running']);

export function stateBadge(state) {
  return h(`span.badge.state-${state || 'unknown'}`, {dataset: {state: state || ''}},
           (state || '?').replace('_', ' '));
}

// Jobs come as an array or wrapped in {jobs: [...]}; either is read.
export function jobsOf(body) {
  if (Array.isArray(body)) return body;
  return (body && (body.jobs || body.items)) || [];
}

// The job's target as a person would name it: the figure's name or the one the submitter gave
// (the daemon calls an unnamed shape "shape"), else the start of its shape hash (the same for the
// same shape anywhere on the table).
export function jobTitle(job) {
  const name = job.name || job.figure || (job.shape && job.shape.name);
  if (name && name !== 'shape') return name;
  return job.shape_hash ? `shape ${String(job.shape_hash).slice(0, 8)}` : '';
}

// "27 cubies · soma, 7 parts · ≤ 2 regrasps": the request in brief, from the job view.
export function requestBrief(job) {
  const r = job.request;
  if (!r) return '';
  const out = [];
  if (r.target && r.target.cubies) out.push(`${r.target.cubies} cubies`);
  if (r.parts) out.push(`${r.parts.count} parts`);
  if (r.robot_brief) out.push(r.robot_brief);
  return out.join(' · ');
}

// The mark of a job answered from the cache, naming the job that was planned.
export function cachedMark(job) {
  if (!job.source_job) return null;
  return h('span.tag.cached', {title: `Answered from job ${job.source_job}`, dataset: {testid: 'cached'}},
           'cached');
}

const MAX_ROWS = 200;
const FULL_EVERY = 5;
const SORTS = {
  newest: {label: 'newest first', cmp: null},
  name: {label: 'name', cmp: (a, b) => jobTitle(a).localeCompare(jobTitle(b))},
  state: {label: 'state', cmp: (a, b) => STATES.indexOf(a.state) - STATES.indexOf(b.state)},
  time: {label: 'longest first', cmp: (a, b) => (elapsed(b) || 0) - (elapsed(a) || 0)},
};

// A job's progress counters in a few words: "7,680 solutions · 1 plan".
export function progressLine(job) {
  const p = job.progress || {};
  const parts = [];
  const plural = (n, one, many) => `${number(n)} ${n === 1 ? one : many}`;
  if (typeof p.solutions_examined === 'number') parts.push(plural(p.solutions_examined, 'solution', 'solutions'));
  if (typeof p.plans_found === 'number') parts.push(plural(p.plans_found, 'plan', 'plans'));
  for (const [k, v] of Object.entries(p))
    if (typeof v === 'number' && !['solutions_examined', 'plans_found'].includes(k)) parts.push(`${k.replace(/_/g, ' ')} ${number(v)}`);
  return parts.slice(0, 3).join(' · ');
}

// Planning time once started, else time waiting in the queue.
function elapsed(job) {
  const t = job.timings || {};
  if (t.started_at && typeof t.planning_s === 'number') return t.planning_s;
  if (typeof t.queued_s === 'number') return t.queued_s;
  return typeof t.total_s === 'number' ? t.total_s : null;
}

// What a bulk cancel did, in a sentence: "2 cancelled, 1 asked to stop, 1 had finished".
export function bulkCancelSummary(body) {
  const c = (body && body.counts) || {};
  const out = [];
  if (c.cancelled) out.push(`${c.cancelled} cancelled`);
  if (c.requested) out.push(`${c.requested} running ${c.requested === 1 ? 'job' : 'jobs'} asked to stop`);
  if (c.finished) out.push(`${c.finished} had finished`);
  if (c.not_found) out.push(`${c.not_found} not found`);
  return out.join(', ') || 'nothing to cancel';
}

export class HomeView {
  constructor(app, {cloneOf = null} = {}) {
    this.app = app;
    this.selected = new Set();  // ids of active jobs ticked for a bulk cancel
    this.workers = new WorkersPanel();
    this.hour = new StatsPanel();
    this.filter = sessionStorage.getItem('somaplan.filter') || '';
    this.jobs = null;
    this.submit = new SubmitForm(app, (job) => this.onSubmitted(job));
    this.tbody = h('tbody');
    this.filters = h('div.filters', {role: 'group', 'aria-label': 'Filter by state'});
    this.note = h('div.note', {role: 'status'});
    this.query = sessionStorage.getItem('somaplan.search') || '';
    this.sort = sessionStorage.getItem('somaplan.sort') || 'newest';
    this.search = h('input.search', {type: 'search', placeholder: 'Search name, id, state', value: this.query,
                                     'aria-label': 'Search jobs', dataset: {testid: 'search'},
                                     oninput: () => {
                                       this.query = this.search.value;
                                       sessionStorage.setItem('somaplan.search', this.query);
                                       this.renderJobs();
                                     }});
    this.sortSel = h('select.sort', {'aria-label': 'Sort jobs', dataset: {testid: 'sort'},
                                     onchange: () => {
                                       this.sort = this.sortSel.value;
                                       sessionStorage.setItem('somaplan.sort', this.sort);
                                       this.renderJobs();
                                     }},
                     Object.entries(SORTS).map(([k, v]) => h('option', {value: k, selected: k === this.sort}, v.label)));
    this.selectAll = h('input', {type: 'checkbox', dataset: {testid: 'select-all'},
                                 onchange: () => {
                                   const active = this.shown().filter((j) => ACTIVE.has(j.state));
                                   if (this.selectAll.checked) for (const j of active) this.selected.add(j.id);
                                   else this.selected.clear();
                                   this.renderJobs();
                                 }});
    this.bulkCount = h('span.bulk-count', {dataset: {testid: 'bulk-count'}});
    this.bulkCancel = h('button.small.danger', {type: 'button', dataset: {testid: 'bulk-cancel'},
                                                onclick: () => this.cancelSelected()}, 'Cancel selected');
    this.bulk = h('div.bulk', {hidden: true, role: 'region', 'aria-label': 'Selected jobs'},
                  this.bulkCount, this.bulkCancel,
                  h('button.small', {type: 'button', onclick: () => { this.selected.clear(); this.renderJobs(); }}, 'Clear'));
    this.el = h('div.home',
        h('div.home-main',
          h('div.queue-panels', this.workers.el, this.hour.el),
          h('section.card.jobs', {'aria-label': 'Jobs'},
            h('div.card-head', h('h2', 'Jobs'), this.filters),
            h('div.list-tools', this.search, this.sortSel,
              h('label.select-all', this.selectAll, ' select all queued and running')),
            this.bulk,
            h('table.jobs-table', {dataset: {testid: 'jobs'}},
              h('thead', h('tr', h('th.pick', h('span.sr-only', 'Select')), h('th', 'Job'), h('th', 'Target'), h('th', 'State'),
                            h('th', 'Stage / progress'), h('th', 'Submitted'), h('th.num', 'Time'),
                            h('th', h('span.sr-only', 'Actions')))),
              this.tbody),
            this.note,
            h('p.dim.small-text.keys', 'On a focused row: ', h('kbd', 'x'), ' selects it, ', h('kbd', 'c'),
              ' clones it, ', h('kbd', 'r'), ' resubmits it.'))),
        this.submit.el);
    this.renderFilters();
    if (cloneOf) this.submit.cloneFrom(cloneOf);
  }

  onStats(s) {
    if (s && s.window) this.hour.update(s.window);
  }

  async cancelSelected() {
    const ids = [...this.selected];
    if (!ids.length) return;
    this.bulkCancel.disabled = true;
    try {
      const r = await api.cancelMany(ids);
      this.app.toast(`Bulk cancel: ${bulkCancelSummary(r)}.`);
      this.selected.clear();
    } catch (err) {
      this.app.toast(`Bulk cancel failed: ${err.message}`);
    } finally {
      this.bulkCancel.disabled = false;
    }
    this.dirty = true;
    this.app.refreshNow();
  }

  // The job's request, posted again as it is: a finished job's identical request is answered by
  // that job (existing); a cancelled or failed one's makes a new job.
  async resubmit(job) {
    try {
      const body = await api.jobRequest(job.id);
      const r = await api.submit(body);
      this.app.toast(r.disposition === 'existing' && r.id === job.id
        ? `The same request is job ${job.id} itself: nothing new to run.`
        : `Resubmitted as job ${r.id}${r.disposition && r.disposition !== 'created' ? ` (${r.disposition.replace('_', ' ')})` : ''}.`);
    } catch (err) {
      this.app.toast(`Resubmit failed: ${err.message}`);
    }
    this.dirty = true;
    this.app.refreshNow();
  }

  toggle(job) {
    if (!ACTIVE.has(job.state)) return;
    if (this.selected.has(job.id)) this.selected.delete(job.id);
    else this.selected.add(job.id);
    this.renderJobs();
  }

  renderFilters() {
    clear(this.filters);
    for (const s of ['', ...STATES]) {
      this.filters.append(h(`button.chip${this.filter === s ? '.on' : ''}`, {
        type: 'button',
        'aria-pressed': this.filter === s ? 'true' : 'false',
        dataset: {filter: s || 'all'},
        onclick: () => {
          this.filter = s;
          sessionStorage.setItem('somaplan.filter', s);
          this.renderFilters();
          this.app.refreshNow();
        },
      }, s ? s.replace('_', ' ') : 'all'));
    }
  }

  onSubmitted(job) {
    this.dirty = true;
    this.app.refreshNow();
  }

  // Every poll asks only for the active jobs (queued and running: few, and the only ones that
  // change). The list (one page of the newest MAX_ROWS jobs, newest first from the daemon) is
  // read again when the active set changes (a job finished or arrived), after a submit or cancel
  // here, on a filter change, and every FULL_EVERY polls (a job answered from the cache is born
  // finished and shows up then).
  async refresh() {
    const filter = this.filter;
    this.polls = (this.polls || 0) + 1;
    const [queued, running, workers] = await Promise.all([
      api.newestJobs({state: 'queued'}), api.newestJobs({state: 'running'}), api.workers().catch(() => null)]);
    if (workers) this.workers.update(workers);
    const active = new Map([...jobsOf(queued), ...jobsOf(running)].map((j) => [j.id, j]));
    const changed = !this.activeIds || active.size !== this.activeIds.size ||
                    [...active.keys()].some((id) => !this.activeIds.has(id));
    this.activeIds = new Set(active.keys());
    const full = changed || this.dirty || !this.all || this.allFilter !== filter || this.polls % FULL_EVERY === 0;
    if (full) {
      this.dirty = false;
      const page = await api.newestJobs({state: filter || undefined, limit: MAX_ROWS});
      if (filter !== this.filter) return;  // the filter changed while asking
      this.all = jobsOf(page);
      this.total = typeof page.total === 'number' ? page.total : this.all.length;
      this.allFilter = filter;
    } else {
      this.all = this.all.map((j) => active.get(j.id) || j).filter((j) => !filter || j.state === filter);
    }
    this.jobs = this.all;
    this.renderJobs();
  }

  // The jobs on screen: the page read, searched and sorted here.
  shown() {
    const q = this.query.trim().toLowerCase();
    let jobs = (this.jobs || []).filter((j) => !q ||
        [j.id, jobTitle(j), j.state, j.source_job || ''].some((s) => String(s).toLowerCase().includes(q)));
    const cmp = (SORTS[this.sort] || SORTS.newest).cmp;
    if (cmp) jobs = [...jobs].sort(cmp);
    return jobs;
  }

  renderJobs() {
    clear(this.tbody);
    const jobs = this.shown();
    for (const job of jobs) {
      const open = () => { location.hash = `#/jobs/${encodeURIComponent(job.id)}`; };
      // One Tab stop per row (its link); cancel is reached by mouse here, by keyboard on the
      // job's own page.
      const active = ACTIVE.has(job.state);
      const pick = active ? h('input', {type: 'checkbox', tabindex: -1, checked: this.selected.has(job.id),
                                        'aria-label': `Select job ${job.id}`, dataset: {action: 'select'},
                                        onclick: (e) => e.stopPropagation(),
                                        onchange: () => this.toggle(job)}) : null;
      const act = (label, action, f, title) => h('button.small', {type: 'button', tabindex: -1, title, dataset: {action},
                                                                  onclick: (e) => { e.stopPropagation(); f(); }}, label);
      const resubmit = act('Resubmit', 'resubmit', () => this.resubmit(job), 'Submit the same request again');
      const clone = act('Clone', 'clone', () => { location.hash = `#/clone/${encodeURIComponent(job.id)}`; },
                        'Open the submit form filled in with this request, to edit');
      const cancel = active ? h('button.small.danger', {
        title: 'Cancel this job',
        tabindex: -1,
        dataset: {action: 'cancel'},
        onclick: async (e) => {
          e.stopPropagation();
          e.target.disabled = true;
          try {
            await api.cancel(job.id);
          } catch (err) {
            this.app.toast(`Cancel failed: ${err.message}`);
          }
          this.dirty = true;
          this.app.refreshNow();
        },
      }, 'Cancel') : null;
      const keys = (e) => {
        if (e.altKey || e.ctrlKey || e.metaKey) return;
        if (e.key === 'x') { e.preventDefault(); this.toggle(job); this.focusRow(job.id); }
        else if (e.key === 'c') { e.preventDefault(); clone.click(); }
        else if (e.key === 'r') { e.preventDefault(); resubmit.click(); }
      };
      this.tbody.append(h(`tr.job-row${this.selected.has(job.id) ? '.selected' : ''}`, {dataset: {id: job.id, state: job.state}, onclick: open},
          h('td.pick', pick),
          h('td.mono', {dataset: {label: 'Job'}}, h('a', {href: `#/jobs/${encodeURIComponent(job.id)}`, onkeydown: keys}, String(job.id))),
          h('td.target', {dataset: {label: 'Target'}}, h('span.job-name', {dataset: {testid: 'job-name'}}, jobTitle(job)),
            cachedMark(job), h('div.dim.small-text', requestBrief(job))),
          h('td', {dataset: {label: 'State'}}, stateBadge(job.state)),
          h('td.dim', {dataset: {label: 'Progress'}},
            job.source_job ? `answered from job ${job.source_job}` : [job.stage, progressLine(job)].filter(Boolean).join(' — '),
            job.cancel_requested && ACTIVE.has(job.state) ? h('span.tagline.inline', ' · cancel requested') : null),
          h('td.dim.nowrap', {dataset: {label: 'Submitted'}}, clock((job.timings || {}).created_at || job.created_at)),
          h('td.num.nowrap', {dataset: {label: 'Time'}}, duration(elapsed(job))),
          h('td.actions', cancel, resubmit, clone)));
    }
    // Selection holds only jobs still active and shown.
    const activeShown = new Set(jobs.filter((j) => ACTIVE.has(j.state)).map((j) => j.id));
    for (const id of [...this.selected]) if (!activeShown.has(id)) this.selected.delete(id);
    for (const box of this.tbody.querySelectorAll('input[data-action=select]'))
      box.checked = this.selected.has(box.closest('tr').dataset.id);
    this.selectAll.checked = activeShown.size > 0 && this.selected.size === activeShown.size;
    this.selectAll.disabled = activeShown.size === 0;
    this.bulk.hidden = this.selected.size === 0;
    this.bulkCount.textContent = `${this.selected.size} selected`;
    const n = (this.jobs || []).length;
    this.note.textContent = jobs.length ?
        [this.total > n ? `The newest ${n} of ${this.total} jobs.` : '',
         jobs.length < n ? `${jobs.length} match the search.` : ''].filter(Boolean).join(' ') :
        (this.query.trim() && n ? 'No job matches the search.' :
         this.filter ? `No ${this.filter.replace('_', ' ')} jobs.` : 'No jobs yet: submit one.');
  }

  focusRow(id) {
    const a = this.tbody.querySelector(`tr.job-row[data-id="${CSS.escape(id)}"] td.mono a`);
    if (a) a.focus();
  }

  destroy() {
    this.submit.destroy();
  }
}
