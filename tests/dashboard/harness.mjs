// What the dashboard's browser runs share: the real daemon as a child process, and Debian's
// Chromium driven by playwright-core (run.mjs for the tests, screenshots.mjs for docs/dashboard.md).
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {spawn} from 'node:child_process';

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// The daemon under test: a real process on a real port with a real data directory.
export class Daemon {
  constructor(binary, dashboard, out) {
    this.binary = binary;
    this.dashboard = dashboard;
    this.log = fs.openSync(path.join(out, 'daemon.log'), 'a');
    this.dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'somaplan-dash-data-'));
    this.proc = null;
  }

  get base() {
    return `http://127.0.0.1:${this.port}`;
  }

  // port 0: any free port, learnt from --port-file; a restart passes the same port again.
  // extra: more flags (a token, the worker count). The data directory stays across restarts.
  async start(port, extra = []) {
    const portFile = path.join(this.dataDir, 'port');
    fs.rmSync(portFile, {force: true});
    const argv = ['--bind', '127.0.0.1', '--port', String(port), '--port-file', portFile,
                  '--data-dir', this.dataDir, '--dashboard-dir', this.dashboard, '--grace', '1',
                  '--log-level', 'warn', ...extra];
    fs.writeSync(this.log, `\n=== ${new Date().toISOString()} ${this.binary} ${argv.join(' ')}\n`);
    this.proc = spawn(this.binary, argv, {stdio: ['ignore', this.log, this.log]});
    let exited = null;
    this.proc.on('exit', (code, sig) => { exited = `exit ${code} ${sig || ''}`; });
    const t0 = Date.now();
    while (Date.now() - t0 < 15000) {
      if (exited) throw new Error(`daemon ${exited} at start-up (see daemon.log)`);
      const text = fs.existsSync(portFile) ? fs.readFileSync(portFile, 'utf8').trim() : '';
      if (text) {
        this.port = Number(text);
        try {
          const r = await fetch(`${this.base}/healthz`);
          if (r.ok) return;
        } catch { /* not answering yet */ }
      }
      await sleep(50);
    }
    throw new Error('daemon not healthy after 15 s');
  }

  async stop(signal = 'SIGTERM') {
    const p = this.proc;
    if (!p || p.exitCode !== null || p.signalCode !== null) return;
    const done = new Promise((r) => p.once('exit', r));
    p.kill(signal);
    const t = setTimeout(() => p.kill('SIGKILL'), 10000);
    await done;
    clearTimeout(t);
    this.proc = null;
  }

  // A direct call to the API (the tests' own view of the truth, beside the page's).
  async api(method, p, body, token) {
    const headers = {};
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    if (token) headers['Authorization'] = `Bearer ${token}`;
    const r = await fetch(`${this.base}${p}`, {method, headers, body: body === undefined ? undefined : JSON.stringify(body)});
    const text = await r.text();
    let json = null;
    try { json = JSON.parse(text); } catch { /* text routes */ }
    return {status: r.status, json, text};
  }
}

// Debian's Chromium, headless, with a fresh profile; returns {context, userData}.
export async function launchBrowser(chromium, executablePath, viewport = {width: 1400, height: 950}) {
  const userData = fs.mkdtempSync(path.join(os.tmpdir(), 'somaplan-dash-chromium-'));
  const context = await chromium.launchPersistentContext(userData, {
    handleSIGINT: false,
    handleSIGTERM: false,
    executablePath,
    headless: true,
    acceptDownloads: true,
    viewport,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
  });
  return {context, userData};
}
