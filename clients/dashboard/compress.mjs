// Writes a gzip (.gz) and a brotli (.br) copy beside each text asset of the built page, so the
// daemon can send the bundle compressed (api/src/static_files.cc picks the copy the browser's
// Accept-Encoding allows) without compressing on every request or linking a compression
// library: node's own zlib does it once, at build time. Run after `vite build` (npm run build).
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const out = process.env.SOMAPLAN_DASHBOARD_OUT || 'dist';
const TEXT = /\.(html|js|mjs|css|json|svg|map|txt)$/;
const MIN_BYTES = 1024;  // smaller files gain nothing worth a second request path

function walk(dir) {
  return fs.readdirSync(dir, {withFileTypes: true}).flatMap((e) =>
      e.isDirectory() ? walk(path.join(dir, e.name)) : [path.join(dir, e.name)]);
}

let before = 0, gz = 0, br = 0;
for (const file of walk(out)) {
  if (!TEXT.test(file)) continue;
  const data = fs.readFileSync(file);
  if (data.length < MIN_BYTES) continue;
  const g = zlib.gzipSync(data, {level: 9});
  const b = zlib.brotliCompressSync(data, {params: {[zlib.constants.BROTLI_PARAM_QUALITY]: 11,
                                                    [zlib.constants.BROTLI_PARAM_SIZE_HINT]: data.length}});
  fs.writeFileSync(`${file}.gz`, g);
  fs.writeFileSync(`${file}.br`, b);
  before += data.length, gz += g.length, br += b.length;
}
console.log(`compressed ${(before / 1024).toFixed(0)} kB of assets: gzip ${(gz / 1024).toFixed(0)} kB, ` +
            `brotli ${(br / 1024).toFixed(0)} kB`);
