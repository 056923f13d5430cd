#!/usr/bin/env node
// The single-file build's bundler (run by scripts/build_dist.py): each entry
// ES module with everything it imports becomes one classic script, by Rollup
// (npm @rollup/wasm-node: its parser is WebAssembly, no native binary).
//
//   node scripts/dist-bundle.mjs [--format es] [--global FILE=NAME]... [--licences DIR] SCRIPT...
//
// Each SCRIPT is an entry module, or several joined by '+' (a.js+b.js: one
// script that evaluates them in this order, each module once, as a page's
// module scripts are). Prints one JSON object, {rollup, bundles: [{entry,
// code, modules}]}: per SCRIPT, the classic script and the files bundled into
// it, in order.
//
//   --global FILE=NAME  imports of FILE read the global NAME instead: its
//                       default import is NAME, each of FILE's named exports
//                       (read from FILE) the property of NAME of that name.
//                       wasm-bindgen's no-modules glue defines `wasm_bindgen`,
//                       the init function with the exports of the web glue
//                       (FILE) as its properties. An import of a name FILE does
//                       not export is an error.
//   --format es         ES modules instead of classic scripts (the served site,
//                       scripts/build.py): `import.meta` stays as it is, so that
//                       `new URL('./worker.js', import.meta.url)` names the file
//                       beside the bundle
//   --licences DIR      a bundled module in a folder under DIR with a LICENSE
//                       file beside it (a vendored library) puts that licence
//                       at the top of the script
//
// The output is the sources in dependency order, comments kept, nothing
// removed (no tree-shaking, no minifying): each module is evaluated once, as
// the served page evaluates it, and no code but the sources' (no bundler
// helpers). `import.meta.url` becomes `location.href`;
// any other `import.meta`, an import that resolves to no file, and every other
// Rollup warning fail the build. Circular imports are valid modules and are
// bundled (reported on stderr); dynamic imports are inlined.

import { readFileSync } from 'node:fs';
import path from 'node:path';
import { argv, cwd, exit, stderr, stdout } from 'node:process';

function die(msg) {
  stderr.write(`dist-bundle: error: ${msg}\n`);
  exit(1);
}

const globals = {};
const entries = [];
let licences = null;
let format = 'iife';
for (let i = 2; i < argv.length; i += 1) {
  const a = argv[i];
  if (a === '--format') {
    format = argv[++i];
    if (format !== 'es' && format !== 'iife') die(`--format is es or iife, got '${format}'`);
  } else if (a === '--global') {
    const m = /^(.+)=([A-Za-z_$][\w$]*)$/.exec(argv[++i] || '');
    if (!m) die(`--global needs FILE=NAME, got '${argv[i]}'`);
    globals[path.resolve(m[1])] = m[2];
  } else if (a === '--licences') {
    licences = path.resolve(argv[++i] || die('--licences needs a folder'));
  } else if (a.startsWith('-')) {
    die(`unknown option ${a}`);
  } else {
    entries.push(a.split('+').map((e) => path.resolve(e)));
  }
}
if (!entries.length) die('no entry module given');

let rollup;
let VERSION;
try {
  ({ rollup, VERSION } = await import('@rollup/wasm-node'));
} catch (e) {
  die(`cannot load @rollup/wasm-node from node_modules (run \`make setup\` or \`npm ci\`): ${e.message}`);
}

const rel = (p) => path.relative(cwd(), p) || p;

/** import.meta.url -> location.href; any other import.meta is an error. */
const importMeta = {
  name: 'halfcar-import-meta',
  resolveImportMeta(property, { moduleId }) {
    if (format === 'es') return null; // a module keeps its import.meta
    if (property === 'url') return 'location.href';
    this.error(`${rel(moduleId)}: import.meta${property ? `.${property}` : ''} has no classic-script equivalent (only import.meta.url does)`);
    return null;
  },
};

const GLOBAL_PREFIX = '\0halfcar-global:';
const ENTRY_PREFIX = '\0halfcar-entry:';
const entryModules = new Map(); // id -> source, for a SCRIPT of several modules

/**
 * Imports of a --global FILE become a module of our own that reads the
 * global; any other import must be a relative file import (Rollup resolves
 * it, and fails when there is no such file).
 */
const resolveImports = {
  name: 'halfcar-imports',
  resolveId(source, importer) {
    if (!importer) return entryModules.has(source) ? source : null;
    if (entryModules.has(importer)) return source; // the absolute paths it lists
    if (!source.startsWith('./') && !source.startsWith('../')) {
      this.error(`${rel(importer)}: import of '${source}': only relative imports of files can be bundled`);
    }
    const file = path.resolve(path.dirname(importer), source);
    return file in globals ? GLOBAL_PREFIX + file : null;
  },
  load(id) {
    if (entryModules.has(id)) return entryModules.get(id);
    if (!id.startsWith(GLOBAL_PREFIX)) return null;
    const file = id.slice(GLOBAL_PREFIX.length);
    let code;
    try {
      code = readFileSync(file, 'utf8');
    } catch (e) {
      this.error(`${rel(file)} (read for its export names): ${e.message}`);
    }
    const names = [];
    for (const node of this.parse(code).body) {
      if (node.type === 'ExportAllDeclaration') this.error(`${rel(file)}: 'export *' leaves its names unknown`);
      if (node.type !== 'ExportNamedDeclaration') continue;
      const d = node.declaration;
      if (d && d.type === 'VariableDeclaration') {
        for (const v of d.declarations) {
          if (v.id.type !== 'Identifier') this.error(`${rel(file)}: a destructuring export leaves its names unknown`);
          names.push(v.id.name);
        }
      } else if (d) {
        names.push(d.id.name);
      }
      for (const sp of node.specifiers) names.push(sp.exported.type === 'Identifier' ? sp.exported.name : sp.exported.value);
    }
    const named = names.filter((n) => n !== 'default' && /^[A-Za-z_$][\w$]*$/.test(n));
    return `const g = ${globals[file]};\nexport default g;\nexport const { ${named.join(', ')} } = g;\n`;
  },
};

function onLog(level, log, handler) {
  if (level !== 'warn') return handler(level, log);
  if (log.code === 'CIRCULAR_DEPENDENCY') {
    stderr.write(`dist-bundle: note: ${log.message}\n`);
    return undefined;
  }
  return handler('error', log);
}

function licenceBanner(modules) {
  if (!licences) return '';
  const found = new Map(); // LICENSE path -> text
  for (const m of modules) {
    const lic = path.join(path.dirname(m), 'LICENSE');
    if (!m.startsWith(licences + path.sep) || found.has(lic)) continue;
    let text;
    try {
      text = readFileSync(lic, 'utf8').trim();
    } catch (_) {
      continue; // no LICENSE beside it
    }
    if (text.includes('*/')) die(`${rel(lic)} contains '*/'`);
    found.set(lic, text);
  }
  return [...found].map(([lic, text]) => `/* ${rel(lic)} (bundled below):\n\n${text}\n*/\n`).join('');
}

const bundles = [];
let cache;
for (const group of entries) {
  const entry = group.map(rel).join(' + ');
  let input = group[0];
  if (group.length > 1) {
    input = ENTRY_PREFIX + entry;
    entryModules.set(input, group.map((e) => `import ${JSON.stringify(e)};\n`).join(''));
  }
  let bundle;
  let output;
  try {
    bundle = await rollup({
      input,
      treeshake: false,
      cache,
      plugins: [resolveImports, importMeta],
      onLog,
    });
    cache = bundle.cache;
    ({ output } = await bundle.generate({
      format,
      inlineDynamicImports: true,
      strict: true,
      generatedCode: 'es2015',
    }));
  } catch (e) {
    die(`${entry}: ${e.message}${e.frame ? `\n${e.frame}` : ''}`);
  } finally {
    if (bundle) await bundle.close();
  }
  if (output.length !== 1) die(`${entry}: Rollup produced ${output.length} files, not one script`);
  const modules = output[0].moduleIds.filter((id) => !id.startsWith(GLOBAL_PREFIX) && !entryModules.has(id));
  const banner = `// Bundle of ${entry} by Rollup ${VERSION} (scripts/dist-bundle.mjs, run by scripts/${format === 'es' ? 'build.py' : 'build_dist.py'} from the www/ sources; do not edit).\n`;
  bundles.push({ entry, code: banner + licenceBanner(modules) + output[0].code, modules });
}
stdout.write(`${JSON.stringify({ rollup: VERSION, bundles })}\n`);
