// wiresim report: every Scope as zoomable uPlot charts, a panel per signal, from the JSON embedded in the page.
// The page records on <body> how many series it was asked to draw and how many uPlot drew
// (data-series-expected, data-series-drawn) and the errors it met (data-errors), so that a
// headless browser can check it (tests/report_test.py).
(function () {
  "use strict";
  const palette = ["#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad", "#d35400", "#16a085",
                   "#7f8c8d", "#b8860b", "#2c3e50", "#e84393"];
  const drawn = new Set();
  const errors = [];
  let expected = 0;

  function publish() {
    document.body.dataset.seriesExpected = String(expected);
    document.body.dataset.seriesDrawn = String(drawn.size);
    document.body.dataset.errors = String(errors.length);
    document.getElementById("errors").textContent = errors.join("\n");
  }
  window.addEventListener("error", function (e) { errors.push(String(e.message)); publish(); });

  // One chart per signal of a Scope, stacked: the cursor and the time zoom are shared.
  function scopeCharts(scope, index) {
    const el = document.getElementById("scope-" + index);
    const key = uPlot.sync("scope-" + index).key;
    const charts = [];
    let syncing = false;
    function shareZoom(u, scale) {
      if (scale !== "x" || syncing) return;
      syncing = true;
      charts.forEach(function (other) {
        if (other !== u) other.setScale("x", { min: u.scales.x.min, max: u.scales.x.max });
      });
      syncing = false;
    }
    const names = scope.columns.slice(1);
    names.forEach(function (name, i) {
      const panel = document.createElement("div");
      el.appendChild(panel);
      expected += 1;
      const last = i === names.length - 1;
      const opts = {
        width: Math.max(400, el.clientWidth || 900),
        height: last ? 190 : 160,
        series: [{ label: "time [s]" },
                 { label: name, stroke: palette[i % palette.length], width: 1.5 }],
        scales: { x: { time: false } },
        axes: [{ label: last ? "time [s]" : null, size: last ? 50 : 30 },
               { label: name, size: 80 }],
        cursor: { sync: { key: key }, drag: { x: true, y: false } },
        hooks: {
          drawSeries: [function () { drawn.add(index + ":" + i); }],
          setScale: [shareZoom],
          draw: [publish],
        },
      };
      charts.push(new uPlot(opts, [scope.data[0], scope.data[i + 1]], panel));
    });
    return charts;
  }

  try {
    const data = JSON.parse(document.getElementById("scope-data").textContent);
    const charts = [].concat.apply([], data.scopes.map(scopeCharts));
    window.addEventListener("resize", function () {
      charts.forEach(function (u) {
        u.setSize({ width: Math.max(400, u.root.parentNode.clientWidth), height: u.height });
      });
    });
  } catch (e) {
    errors.push(String(e && e.message || e));
  }
  publish();
})();
