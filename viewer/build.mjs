#!/usr/bin/env node
// Builds the viewer: node viewer/build.mjs --out DIR [--single FILE.html [--recording FILE]]
//   DIR/index.html, DIR/viewer.js (one IIFE bundle, three.js and uPlot included), DIR/viewer.css.
//   --single FILE.html additionally writes a self-contained page (CSS and JS inlined, and the
//   recording inlined as base64 when --recording is given), the way `dyson view --html` does.
// Nothing is fetched at run time.

import { build } from 'esbuild';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));

function arg(name) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : undefined;
}

/** Replaces the region between `<!-- NAME:BEGIN -->` and `<!-- NAME:END -->` (both included). */
export function replaceRegion(html, name, content) {
  const begin = `<!-- ${name}:BEGIN -->`;
  const end = `<!-- ${name}:END -->`;
  const a = html.indexOf(begin);
  const b = html.indexOf(end);
  if (a < 0 || b < a) throw new Error(`index.html has no ${name} region`);
  return html.slice(0, a) + content + html.slice(b + end.length);
}

/** The self-contained page: index.html with viewer.css, viewer.js and the recording inlined. */
export function inlinePage(indexHtml, js, css, recordingBytes) {
  let html = replaceRegion(indexHtml, 'DYSON-VIEWER-CSS', `<style>${css}</style>`);
  html = replaceRegion(
    html,
    'DYSON-RECORDING',
    recordingBytes
      ? `<script id="dyson-recording" type="application/octet-stream">${Buffer.from(recordingBytes).toString('base64')}</script>`
      : '',
  );
  return replaceRegion(html, 'DYSON-VIEWER-JS', `<script>${js}</script>`);
}

export async function buildViewer(out) {
  mkdirSync(out, { recursive: true });
  await build({
    entryPoints: [join(here, 'src', 'main.js')],
    bundle: true,
    format: 'iife',
    minify: true,
    target: ['es2022'],
    outfile: join(out, 'viewer.js'),
    legalComments: 'eof',
    logLevel: 'warning',
  });
  writeFileSync(join(out, 'index.html'), readFileSync(join(here, 'index.html')));
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const out = resolve(arg('--out') || join(here, 'dist'));
  await buildViewer(out);
  const single = arg('--single');
  if (single) {
    const rec = arg('--recording');
    const page = inlinePage(
      readFileSync(join(out, 'index.html'), 'utf8'),
      readFileSync(join(out, 'viewer.js'), 'utf8'),
      readFileSync(join(out, 'viewer.css'), 'utf8'),
      rec ? readFileSync(rec) : null,
    );
    writeFileSync(resolve(single), page);
  }
}
