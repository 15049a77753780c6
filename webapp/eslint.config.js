// ESLint's recommended rules over the web app's own modules. The pages run in the browser and the
// unit tests in Node, so each gets its own globals: a test using `document`, or a page using
// `process`, is then an error rather than a crash at run time.
import js from '@eslint/js';
import globals from 'globals';

export default [
  // ESLint skips node_modules by itself; said here too so that the list of what is not linted
  // is in one place.
  { ignores: ['node_modules/'] },
  js.configs.recommended,
  {
    files: ['app/**/*.js', 'dashboard/**/*.js', 'lib/**/*.js'],
    languageOptions: { globals: globals.browser },
  },
  {
    files: ['test/**/*.js', 'eslint.config.js'],
    languageOptions: { globals: globals.node },
  },
];
