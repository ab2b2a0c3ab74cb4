(function () {
  // sortable tables: click a header to sort by it, again to reverse
  document.querySelectorAll('table.sortable').forEach(function (table) {
    table.querySelectorAll('th').forEach(function (th, col) {
      th.addEventListener('click', function () {
        var asc = !th.classList.contains('asc');
        table.querySelectorAll('th').forEach(function (h) { h.classList.remove('asc', 'desc'); });
        th.classList.add(asc ? 'asc' : 'desc');
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = a.cells[col], y = b.cells[col];
          var u = x.hasAttribute('data-v') ? x.getAttribute('data-v') : x.textContent;
          var v = y.hasAttribute('data-v') ? y.getAttribute('data-v') : y.textContent;
          var nu = parseFloat(u), nv = parseFloat(v);
          var r;
          if (!isNaN(nu) && !isNaN(nv)) r = nu - nv;
          else if (!isNaN(nu)) r = -1; else if (!isNaN(nv)) r = 1;
          else r = u.localeCompare(v);
          return asc ? r : -r;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  // comparison view
  var sceneSel = document.getElementById('cmp-scene');
  var selA = document.getElementById('cmp-a'), selB = document.getElementById('cmp-b');
  var imgA = document.getElementById('cmp-img-a'), imgB = document.getElementById('cmp-img-b');
  var clip = document.getElementById('cmp-clip'), pos = document.getElementById('cmp-pos');
  var zoom = document.getElementById('cmp-zoom'), caption = document.getElementById('cmp-caption');
  var showB = true;
  function mode() { return document.querySelector('input[name=cmp-mode]:checked').value; }
  function fill(sel, list, idx) {
    sel.innerHTML = '';
    list.forEach(function (im, i) {
      var o = document.createElement('option'); o.value = im.src; o.textContent = im.label; sel.appendChild(o);
    });
    if (list.length) sel.selectedIndex = Math.min(idx, list.length - 1);
  }
  function layout() {
    var z = parseFloat(zoom.value);
    var w = (imgA.naturalWidth || 0) * z, h = (imgA.naturalHeight || 0) * z;
    [imgA, imgB].forEach(function (im) { im.style.width = w + 'px'; im.style.height = h + 'px'; });
    var f = mode() === 'slider' ? pos.value / 100 : (showB ? 1 : 0);
    clip.style.width = (w * f) + 'px';
    pos.disabled = mode() !== 'slider';
    var a = selA.options[selA.selectedIndex], b = selB.options[selB.selectedIndex];
    caption.textContent = mode() === 'slider'
      ? 'left of the line: B = ' + (b ? b.textContent : '') + '; right: A = ' + (a ? a.textContent : '')
      : 'showing ' + (showB ? 'B = ' + (b ? b.textContent : '') : 'A = ' + (a ? a.textContent : ''));
  }
  function load() { imgA.src = selA.value; imgB.src = selB.value; layout(); }
  function setScene(s) {
    var list = IMAGES[s] || [];
    fill(selA, list, 0); fill(selB, list, 1); load();
  }
  Object.keys(IMAGES).forEach(function (s) {
    var o = document.createElement('option'); o.value = s; o.textContent = s; sceneSel.appendChild(o);
  });
  sceneSel.addEventListener('change', function () { setScene(sceneSel.value); });
  [selA, selB].forEach(function (s) { s.addEventListener('change', load); });
  [imgA, imgB].forEach(function (im) { im.addEventListener('load', layout); });
  pos.addEventListener('input', layout); zoom.addEventListener('change', layout);
  document.querySelectorAll('input[name=cmp-mode]').forEach(function (r) { r.addEventListener('change', layout); });
  function flip() { showB = !showB; if (mode() !== 'flip') { document.querySelector('input[value=flip]').checked = true; } layout(); }
  document.getElementById('cmp-flip').addEventListener('click', flip);
  document.addEventListener('keydown', function (ev) {
    if ((ev.key === 'f' || ev.key === 'F') && ev.target.tagName !== 'INPUT' && ev.target.tagName !== 'SELECT') flip();
  });
  window.cmpPick = function (scene, src, which) {
    if (sceneSel.value !== scene) { sceneSel.value = scene; setScene(scene); }
    var sel = which ? selB : selA;
    for (var i = 0; i < sel.options.length; i++) if (sel.options[i].value === src) sel.selectedIndex = i;
    load();
    document.getElementById('compare').scrollIntoView();
  };
  if (sceneSel.options.length) setScene(sceneSel.value);
})();
