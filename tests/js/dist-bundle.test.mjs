// The single-file build's bundler (scripts/dist-bundle.mjs, Rollup) on a
// corpus of module graphs: each bundle, run as a classic script, must give
// what the same modules give when Node imports them as ES modules, and the
// expected value. The corpus holds what a hand-made JavaScript lexer gets
// wrong (regular expressions after `)`, template literals, comments and
// module syntax inside strings), every form of import and export, cycles,
// dynamic import, import.meta.url, the wasm-bindgen glue read from its
// global, several entries in one script, vendored licences, and the errors.
// No browser: Node and the npm packages (Rollup) only.
//
//   node --test tests/js/dist-bundle.test.mjs     (`make test-js`, part of `make test`)

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import vm from 'node:vm';

const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');

const BUNDLER = join(ROOT, 'scripts', 'dist-bundle.mjs');

// The stand-in for www/pkg/halfcar.js: an ES module for the native run, and
// its no-modules form (a classic script defining the global) for the bundle.
const GLUE_ESM = `export default function init() { return 'init'; }
export function version() { return 'v1'; }
export class Thing { constructor(x) { this.x = x; } twice() { return 2 * this.x; } }
export { version as alias };
`;
const GLUE_CLASSIC = `let wasm_bindgen = (function () {
  function init() { return 'init'; }
  function version() { return 'v1'; }
  class Thing { constructor(x) { this.x = x; } twice() { return 2 * this.x; } }
  return Object.assign(init, { version, Thing, alias: version });
})();
`;

/**
 * name -> {files, want}: js/entry.js of each case ends by calling
 * report(value) (possibly later, after a dynamic import).
 */
const CASES = {
  'regular expressions after ) and }, division after ++': {
    files: {
      'js/lex.js': `export const quote = (s) => { if (s) /'/.test(s); return /"/.test(s); };
export function brace(s) { if (s.length) return /\\{/.test(s); return false; }
export const half = (i) => { let j = i; const h = j++ / 2; return h + j / 2; };
export const cls = /[/*]x/.source;
export const afterBlock = (() => { { } /=/.test('='); return /}/.test('}'); })();
`,
      'js/entry.js': `import { quote, brace, half, cls, afterBlock } from './lex.js';
report([quote('a"'), brace('{'), half(3), cls, afterBlock]);
`,
    },
    want: [true, true, 3.5, '[/*]x', true],
  },
  'comments in strings, strings in comments, template literals with module syntax inside': {
    files: {
      'js/text.js': `export const notComment = '/* not a comment */ // nor this';
export const url = "http://example.invalid/a"; // a comment with 'quotes' and \`ticks\`
/* a block comment with
export const fake = 1;
import x from './nowhere.js'; */
export const tmpl = (a) => \`a\${a}b\${\`inner \${a + 1} }\`}c \${'{'} \\\`
export const fakeToo = 2;
import y from './nowhere.js';
\`;
`,
      'js/entry.js': `import * as t from './text.js';
report([t.notComment, t.url, t.tmpl(1), Object.keys(t).sort()]);
`,
    },
    want: ['/* not a comment */ // nor this', 'http://example.invalid/a',
      "a1binner 2 }c { `\nexport const fakeToo = 2;\nimport y from './nowhere.js';\n", ['notComment', 'tmpl', 'url']],
  },
  'every export form, live bindings': {
    files: {
      'js/ex.js': `export const a = 1, b = 2;
export let counter = 0;
export function bump() { counter += 1; return counter; }
export const { c, d: [e] } = { c: 3, d: [4] };
export default { kind: 'object' };
export { a as aliasA, b as 'string name' };
export async function later() { return 'async'; }
export function* gen() { yield 'gen'; }
export class K { static k() { return 'k'; } }
`,
      'js/re.js': `export { b as reB, default as reDefault } from './ex.js';
export * from './ex.js';
export * as all from './ex.js';
`,
      'js/entry.js': `import obj, { a, b, counter, bump, c, e, aliasA, 'string name' as sn, gen, K, later } from './ex.js';
import { reB, reDefault, all, aliasA as a2 } from './re.js';
const before = counter;
bump();
later().then((l) => report([a, b, c, e, aliasA, sn, obj.kind, before, counter, all.counter, reB, reDefault.kind, a2, [...gen()][0], K.k(), l]));
`,
    },
    want: [1, 2, 3, 4, 1, 2, 'object', 0, 1, 1, 2, 'object', 1, 'gen', 'k', 'async'],
  },
  'import cycles, evaluated in module order': {
    files: {
      'js/a.js': `import { fromB, order } from './b.js';
order.push('a');
export function fromA() { return 'A'; }
export const viaB = () => fromB();
`,
      'js/b.js': `import { fromA } from './a.js';
export const order = ['b'];
export function fromB() { return 'B' + fromA(); }
`,
      'js/entry.js': `import { viaB } from './a.js';
import { order } from './b.js';
report([viaB(), order]);
`,
    },
    want: ['BA', ['b', 'a']],
  },
  'dynamic import, inlined; each module evaluated once': {
    files: {
      'js/once.js': 'globalThis.evaluations = (globalThis.evaluations || 0) + 1;\nexport const n = globalThis.evaluations;\n',
      'js/lazy.js': "import { n } from './once.js';\nexport const lazy = `lazy ${n}`;\n",
      'js/entry.js': `import { n } from './once.js';
import('./lazy.js').then((m) => report([n, m.lazy, globalThis.evaluations]));
`,
    },
    want: [1, 'lazy 1', 1],
  },
  'the glue: default, namespace and named imports read the global': {
    files: {
      'js/entry.js': `import init, * as glue from '../pkg/glue.js';
import { Thing, alias } from '../pkg/glue.js';
report([init(), glue.version(), new glue.Thing(4).twice(), new Thing(1) instanceof glue.Thing, alias(), glue.default === init,
  Object.keys(glue).sort()]);
`,
    },
    want: ['init', 'v1', 8, true, 'v1', true, ['Thing', 'alias', 'default', 'version']],
  },
  'import.meta.url': {
    files: { 'js/entry.js': "report(typeof import.meta.url === 'string' && new URL('../pkg/x.wasm', import.meta.url).pathname.endsWith('/pkg/x.wasm'));\n" },
    want: true,
  },
};

let dir;
before(() => {
  dir = mkdtempSync(join(tmpdir(), 'halfcar-bundle-'));
});
after(() => {
  if (dir) rmSync(dir, { recursive: true, force: true });
});

function writeTree(root, files) {
  for (const [name, text] of Object.entries(files)) {
    mkdirSync(dirname(join(root, name)), { recursive: true });
    writeFileSync(join(root, name), text);
  }
}

/** A case's folder: package.json (ES modules), pkg/glue.js and its files. */
function caseDir(name, files) {
  const root = join(dir, name.replace(/[^a-z0-9]+/gi, '-'));
  writeTree(root, { 'package.json': '{"type": "module"}\n', 'pkg/glue.js': GLUE_ESM, ...files });
  return root;
}

/**
 * scripts/dist-bundle.mjs run in `cwd`, with each case folder's pkg/glue.js
 * mapped to `wasm_bindgen`: {status, stderr, result}.
 */
function runBundler(cwd, scripts, { extra = [], roots = [cwd] } = {}) {
  const globals = roots.flatMap((r) => ['--global', `${join(r, 'pkg', 'glue.js')}=wasm_bindgen`]);
  const r = spawnSync(process.execPath, [BUNDLER, ...globals, ...extra, ...scripts], { cwd, encoding: 'utf8', maxBuffer: 64 << 20 });
  return { status: r.status, stderr: r.stderr, result: r.status === 0 ? JSON.parse(r.stdout) : null };
}

/** Run a classic script after the glue, in a fresh context; resolves to what it reports. */
function runClassic(code, root) {
  return new Promise((resolve, reject) => {
    // structuredClone: the values in this realm, comparable with deepStrictEqual.
    const report = (v) => resolve(structuredClone(v));
    const ctx = vm.createContext({ location: { href: pathToFileURL(join(root, 'index.html')).href }, URL, report });
    try {
      vm.runInContext(GLUE_CLASSIC, ctx, { filename: 'glue.js' });
      vm.runInContext(code, ctx, { filename: 'bundle.js' });
    } catch (e) {
      reject(e);
    }
    setTimeout(() => reject(new Error('the bundle did not report')), 5000).unref();
  });
}

/** The same entry imported by Node as an ES module. */
async function runNative(entry) {
  delete globalThis.evaluations;
  const got = new Promise((resolve) => { globalThis.report = resolve; });
  await import(pathToFileURL(entry).href);
  return got;
}

test('each bundle of the corpus gives what its modules give as ES modules', async (t) => {
  const roots = Object.fromEntries(Object.entries(CASES).map(([name, c]) => [name, caseDir(name, c.files)]));
  // One run of the bundler for every case (one Rollup start).
  const { status, stderr, result } = runBundler(dir, Object.values(roots).map((r) => join(r, 'js', 'entry.js')), { roots: Object.values(roots) });
  assert.equal(status, 0, stderr);
  assert.match(stderr, /note: Circular dependency/, 'the cycle is reported, not refused');
  const bundles = result.bundles;
  assert.equal(bundles.length, Object.keys(CASES).length);
  let i = 0;
  for (const [name, c] of Object.entries(CASES)) {
    const b = bundles[i++];
    await t.test(name, async () => {
      const root = roots[name];
      new vm.Script(b.code); // parses as a classic script: no module syntax left
      const native = await runNative(join(root, 'js', 'entry.js'));
      assert.deepStrictEqual(native, c.want, 'the corpus states what the modules give');
      assert.deepStrictEqual(await runClassic(b.code, root), c.want, 'the bundle gives the same');
    });
  }
});

test('several entries in one script: evaluated in order, shared modules once', async () => {
  const root = caseDir('several entries', {
    'js/shared.js': 'export const log = [];\n',
    'js/first.js': "import { log } from './shared.js';\nlog.push('first');\n",
    'js/second.js': "import { log } from './shared.js';\nlog.push('second');\nreport(log);\n",
  });
  const { status, stderr, result } = runBundler(root, [`${join(root, 'js', 'first.js')}+${join(root, 'js', 'second.js')}`]);
  assert.equal(status, 0, stderr);
  assert.equal(result.bundles.length, 1);
  assert.deepStrictEqual(result.bundles[0].modules.map((m) => m.slice(root.length + 1)), ['js/shared.js', 'js/first.js', 'js/second.js']);
  assert.deepStrictEqual(await runClassic(result.bundles[0].code, root), ['first', 'second']);
});

test('a vendored library bundled carries its LICENSE, once; the sources do not', () => {
  const root = caseDir('licences', {
    'vendor/lib/LICENSE': 'The Lib licence, (c) someone.\n',
    'vendor/lib/lib.js': "import { two } from './two.js';\nexport default () => two;\n",
    'vendor/lib/two.js': 'export const two = 2;\n',
    'vendor/bare/bare.js': 'export const bare = 0;\n',
    'js/entry.js': "import lib from '../vendor/lib/lib.js';\nimport { bare } from '../vendor/bare/bare.js';\nreport([lib(), bare]);\n",
  });
  const { status, stderr, result } = runBundler(root, [join(root, 'js', 'entry.js')], { extra: ['--licences', join(root, 'vendor')] });
  assert.equal(status, 0, stderr);
  const code = result.bundles[0].code;
  assert.equal(code.split('The Lib licence, (c) someone.').length - 1, 1, code.slice(0, 500));
  assert.ok(code.indexOf('The Lib licence') < code.indexOf('(function'), 'at the top');
  assert.match(code, /^\/\/ Bundle of js\/entry\.js by Rollup \d+\.\d+\.\d+/);
});

test('what has no classic-script equivalent, or is not there, fails the bundle with a message', () => {
  const bad = {
    'a bare import': ["import x from 'some-package';\nreport(x);\n", /only relative imports of files can be bundled/],
    'a missing file': ["import { x } from './missing.js';\nreport(x);\n", /missing\.js/],
    'a name the glue does not export': ["import { nothere } from '../pkg/glue.js';\nreport(nothere);\n", /nothere/],
    'import.meta other than url': ["report(import.meta.resolve('./x.js'));\n", /import\.meta\.resolve has no classic-script equivalent/],
    'a syntax error': ['report(1 +);\n', /entry\.js/],
  };
  for (const [name, [src, message]] of Object.entries(bad)) {
    const root = caseDir(`bad ${name}`, { 'js/entry.js': src });
    const { status, stderr } = runBundler(root, [join(root, 'js', 'entry.js')]);
    assert.equal(status, 1, `${name}: exit status`);
    assert.match(stderr, /^dist-bundle: error: /m, name);
    assert.match(stderr, message, name);
  }
});
