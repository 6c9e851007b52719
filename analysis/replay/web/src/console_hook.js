// Imported first by main.js: counts console errors and warnings and uncaught
// errors into <body data-console-errors="N">, so a test (or a researcher
// looking at the DOM) sees any problem that the console reported.
const counts = { n: 0, first: '' };
const note = (what) => {
  counts.n += 1;
  if (!counts.first) counts.first = String(what).slice(0, 300);
  if (document.body) {
    document.body.dataset.consoleErrors = String(counts.n);
    document.body.dataset.consoleFirst = counts.first;
  }
};
for (const level of ['error', 'warn']) {
  const orig = console[level].bind(console);
  console[level] = (...args) => {
    note(`${level}: ${args.map((a) => (a && a.message ? a.message : String(a))).join(' ')}`);
    orig(...args);
  };
}
window.addEventListener('error', (e) => note(`uncaught: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => note(`unhandled rejection: ${e.reason}`));
if (document.body) document.body.dataset.consoleErrors = '0';
