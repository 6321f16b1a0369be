#include "catalog_assets.hpp"

namespace md2tool {

std::string_view catalog_css() {
  return R"css(body { font: 14px/1.4 system-ui, sans-serif; margin: 0; color: #1d1f23; background: #f6f7f9; }
nav { background: #3b4049; padding: 0.5em 1em; }
nav a { color: #fff; text-decoration: none; font-weight: 600; }
main { padding: 1em 1.5em; }
h1 { font-size: 1.4em; margin: 0.2em 0 0.5em; word-break: break-all; }
h2 { font-size: 1.1em; margin: 1.2em 0 0.4em; }
table { border-collapse: collapse; background: #fff; }
th, td { border: 1px solid #d8dbe0; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
#models th[data-type] { cursor: pointer; user-select: none; }
#models th[aria-sort="ascending"]::after { content: " \25b2"; }
#models th[aria-sort="descending"]::after { content: " \25bc"; }
td.n { text-align: right; }
/* An engine's outcome by how bad it is: loads, loads changed, draws nothing, refuses, undefined. */
.o-loads { color: #17692f; }
.o-loads_changed { color: #7a6400; }
.o-draws_nothing { color: #b34700; font-weight: 600; }
.o-refuses { color: #a3201d; font-weight: 600; }
.o-undefined { color: #fff; background: #a3201d; font-weight: 600; padding: 0 0.2em; }
td.verdict { min-width: 7em; }
td.verdict > span { display: block; }
td.verdict .where { font-weight: normal; font-size: 0.9em; }
#models td.name, #models td.folder { overflow-wrap: anywhere; max-width: 20em; }
#models td.name { min-width: 8em; }
#models td.name .error { font-size: 0.85em; }
.sev.error, .error { color: #a3201d; }
.sev.warning, tr.warning td:nth-child(2) { color: #8a5a00; }
tr.error td:nth-child(2) { color: #a3201d; }
img.thumb { display: block; background: #3b4049; }
.previews { display: flex; flex-wrap: wrap; gap: 1em; }
.previews figure { margin: 0; }
.previews img { max-width: 100%; height: auto; background: #3b4049; }
pre { white-space: pre-wrap; background: #fff; border: 1px solid #d8dbe0; padding: 0.5em; max-width: 60em; }
#controls { margin: 0.5em 0 1em; display: flex; gap: 1em; flex-wrap: wrap; align-items: center; }
ol.frames { columns: 4 10em; }
#viewer canvas { width: 512px; height: 512px; background: #3b4049; display: block; }
)css";
}

// Rows carry what the controls read: data-severity and data-codes on the row, data-v on the
// number cells, data-engine and data-loads on the verdict cells.
std::string_view catalog_js() {
  return R"js('use strict';
(function () {
  const table = document.getElementById('models');
  if (!table) return;
  const body = table.tBodies[0];
  const rows = Array.from(body.rows);
  const rank = { error: 0, warning: 1, note: 2, clean: 3 };
  function key(row, col, type) {
    const cell = row.cells[col];
    if (type === 'number') return Number(cell.dataset.v);
    if (type === 'severity') return rank[row.dataset.severity];
    return cell.textContent.toLowerCase();
  }
  Array.from(table.tHead.rows[0].cells).forEach(function (th, col) {
    const type = th.dataset.type;
    if (!type) return;
    th.addEventListener('click', function () {
      const up = th.getAttribute('aria-sort') !== 'ascending';
      for (const other of table.tHead.rows[0].cells) other.removeAttribute('aria-sort');
      th.setAttribute('aria-sort', up ? 'ascending' : 'descending');
      const sorted = rows.slice().sort(function (a, b) {
        const x = key(a, col, type), y = key(b, col, type);
        const c = x < y ? -1 : x > y ? 1 : rows.indexOf(a) - rows.indexOf(b);
        return up ? c : -c;
      });
      for (const r of sorted) body.appendChild(r);
    });
  });
  const filter = document.getElementById('filter');
  const severity = document.getElementById('severity');
  const engine = document.getElementById('engine');
  const shown = document.getElementById('shown');
  function apply() {
    const words = filter.value.toLowerCase().split(/\s+/).filter(Boolean);
    const [eng, loads] = engine.value ? engine.value.split(':') : [null, null];
    let n = 0;
    for (const r of rows) {
      const text = (r.querySelector('.name').textContent + ' ' + r.querySelector('.folder').textContent + ' ' +
                    r.dataset.codes).toLowerCase();
      let ok = words.every(function (w) { return text.includes(w); });
      if (severity.value && r.dataset.severity !== severity.value) ok = false;
      if (eng !== null) {
        const cell = r.querySelector('td.verdict[data-engine="' + eng + '"]');
        if (!cell || cell.dataset.loads !== loads) ok = false;
      }
      r.hidden = !ok;
      n += ok ? 1 : 0;
    }
    shown.textContent = n + ' of ' + rows.length + ' shown';
  }
  filter.addEventListener('input', apply);
  severity.addEventListener('change', apply);
  engine.addEventListener('change', apply);
  apply();
})();
)js";
}

}  // namespace md2tool
