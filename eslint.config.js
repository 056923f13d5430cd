// ESLint (flat config) for the page, its workers, the build helpers, the
// tests and the benchmarks; `make lint` runs it. Vendored and generated code
// (www/vendor, www/pkg, dist) is not ours to lint.
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['www/vendor/**', 'www/pkg/**', 'dist/**', 'target/**', 'node_modules/**', 'tests/e2e/artifacts/**'] },
  js.configs.recommended,
  {
    linterOptions: { reportUnusedDisableDirectives: 'error' },
    rules: {
      // `catch (_)` and `(_, i) =>` say "deliberately unused".
      'no-unused-vars': ['error', { argsIgnorePattern: '^_', caughtErrorsIgnorePattern: '^_', varsIgnorePattern: '^_' }],
      eqeqeq: ['error', 'smart'],
      'no-var': 'error',
      'prefer-const': 'error',
    },
  },
  {
    // The page and its module workers.
    files: ['www/js/**/*.js'],
    languageOptions: { sourceType: 'module', globals: { ...globals.browser, HALFCAR_EMBED: 'readonly' } },
  },
  {
    // The single file's classic page script (scripts/build_dist.py inlines it).
    files: ['scripts/**/*.js'],
    languageOptions: { sourceType: 'script', globals: { ...globals.browser } },
  },
  {
    // Node scripts; the browser tests and benchmarks also pass functions to
    // page.evaluate, which run in the page (hence the browser globals).
    files: ['tests/**/*.mjs', 'bench/**/*.mjs', 'eslint.config.js'],
    languageOptions: { sourceType: 'module', globals: { ...globals.node, ...globals.browser } },
  },
];
