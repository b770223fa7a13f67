// surfbench report: sortable and filterable tables, a progressive enhancement (the page
// reads the same without JavaScript; nothing is fetched). Click or press Enter on a column
// header to sort by it (numbers as numbers, ∞ last; again to reverse); type in the box
// above a table to keep the rows containing the text.
(function () {
  function key(text) {
    var s = text.trim();
    if (s === '∞' || s === 'inf' || s === '∞×') return Infinity;
    if (s === '−∞' || s === '-inf') return -Infinity;
    var m = s.replace(/\s*(ns|µs|ms|s|×|x|%|MB)$/, '').replace('−', '-');
    return /^[-+]?(\d|\.\d)/.test(m) && !isNaN(Number(m)) ? Number(m) : null;
  }
  function compare(a, b) {
    var x = key(a), y = key(b);
    if (x !== null && y !== null) return x < y ? -1 : x > y ? 1 : 0;
    if (x !== null) return -1;
    if (y !== null) return 1;
    return a.localeCompare(b);
  }
  document.querySelectorAll('table.sortable').forEach(function (table) {
    var body = table.tBodies[0];
    var rows = Array.prototype.slice.call(body.rows);
    rows.forEach(function (r, i) { r.dataset.order = i; });
    var box = table.parentNode;
    var bar = document.createElement('div');
    bar.className = 'tablebar';
    var input = document.createElement('input');
    input.type = 'search';
    input.placeholder = 'filter ' + rows.length + ' rows';
    input.setAttribute('aria-label', 'filter the rows of the table below');
    var count = document.createElement('span');
    count.className = 'count';
    count.setAttribute('aria-live', 'polite');
    bar.appendChild(input);
    bar.appendChild(count);
    box.parentNode.insertBefore(bar, box);
    input.addEventListener('input', function () {
      var q = input.value.toLowerCase(), shown = 0;
      rows.forEach(function (r) {
        var keep = r.textContent.toLowerCase().indexOf(q) >= 0;
        r.hidden = !keep;
        if (keep) shown++;
      });
      count.textContent = q ? shown + ' of ' + rows.length + ' rows' : '';
    });
    var heads = table.tHead.rows[0].cells;
    Array.prototype.forEach.call(heads, function (th, j) {
      th.tabIndex = 0;
      th.setAttribute('aria-sort', 'none');
      th.classList.add('sort');
      function sort() {
        var up = th.getAttribute('aria-sort') !== 'ascending';
        Array.prototype.forEach.call(heads, function (h) { h.setAttribute('aria-sort', 'none'); });
        th.setAttribute('aria-sort', up ? 'ascending' : 'descending');
        var sorted = rows.slice().sort(function (a, b) {
          var c = compare(a.cells[j] ? a.cells[j].textContent : '', b.cells[j] ? b.cells[j].textContent : '');
          return (up ? c : -c) || a.dataset.order - b.dataset.order;
        });
        sorted.forEach(function (r) { body.appendChild(r); });
      }
      th.addEventListener('click', sort);
      th.addEventListener('keydown', function (e) { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); sort(); } });
    });
  });
})();
