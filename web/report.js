// The page script of a latent report (inlined by src/report/html.cpp before the Vega builds).
// It embeds every chart of the page (specs in the JSON script element #latent-charts)
// with Vega's AST interpreter (the page's Content-Security-Policy forbids eval), and when all are
// done records the outcome on <body>, for people (a note under a chart that failed) and for the
// headless-browser test:
//   data-charts-total, data-charts-rendered (charts with at least one SVG mark),
//   data-chart-marks (marks per chart, comma separated), data-errors, data-warnings,
//   data-report-done="1" last.
(function () {
  "use strict";
  var errors = [];
  var warnings = [];
  function text(args) {
    return Array.prototype.map.call(args, function (a) {
      return a && a.message ? a.message : String(a);
    }).join(" ").slice(0, 400);
  }
  var consoleError = console.error;
  console.error = function () {
    errors.push("console.error: " + text(arguments));
    return consoleError.apply(console, arguments);
  };
  var consoleWarn = console.warn;
  console.warn = function () {
    warnings.push("console.warn: " + text(arguments));
    return consoleWarn.apply(console, arguments);
  };
  window.addEventListener("error", function (e) {
    errors.push("error: " + (e.message || String(e)));
  });
  window.addEventListener("unhandledrejection", function (e) {
    errors.push("unhandled rejection: " + text([e.reason]));
  });
  var finished = false;
  document.addEventListener("securitypolicyviolation", function (e) {
    errors.push("blocked by the Content-Security-Policy: " + e.violatedDirective + " " +
                e.blockedURI);
    // The violation event is queued when the request is refused, which can be after the charts
    // are done: the counts on <body> stay true to what happened.
    if (finished) publish();
  });

  function marks(el) {
    return el.querySelectorAll("svg g.role-mark > *").length;
  }

  // The error and warning counts and messages on <body> (again whenever one comes late).
  function publish() {
    var body = document.body;
    body.setAttribute("data-errors", String(errors.length));
    body.setAttribute("data-warnings", String(warnings.length));
    if (errors.length || warnings.length) {
      var pre = document.getElementById("latent-messages");
      if (!pre) {
        pre = document.createElement("pre");
        pre.id = "latent-messages";
        body.appendChild(pre);
      }
      pre.textContent = errors.concat(warnings).join("\n");
    }
  }

  function finish(counts) {
    var body = document.body;
    var rendered = counts.filter(function (n) { return n > 0; }).length;
    body.setAttribute("data-charts-total", String(counts.length));
    body.setAttribute("data-charts-rendered", String(rendered));
    body.setAttribute("data-chart-marks", counts.join(","));
    publish();
    finished = true;
    body.setAttribute("data-report-done", "1");
  }

  document.addEventListener("DOMContentLoaded", function () {
    var charts = JSON.parse(document.getElementById("latent-charts").textContent);
    var options = {
      renderer: "svg",
      ast: true,
      actions: {export: true, source: false, compiled: false, editor: false}
    };
    var jobs = charts.map(function (chart) {
      var el = document.getElementById(chart.id);
      return vegaEmbed(el, chart.spec, options)
          .then(function (result) { return result.view.runAsync(); })
          .then(function () { return marks(el); }, function (err) {
            errors.push("chart " + chart.id + ": " + text([err]));
            el.textContent = "This chart could not be drawn: " + text([err]);
            return 0;
          });
    });
    Promise.all(jobs).then(finish);
  });
})();
