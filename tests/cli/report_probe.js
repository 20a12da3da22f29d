// Injected by report_browser.sh into a copy of a page: records on each figure whether
// the browser drew its SVG with a size, and marks images that did not load.
for (const f of document.querySelectorAll("figure")) {
  const s = f.querySelector("svg");
  const r = s ? s.getBoundingClientRect() : null, b = s ? s.getBBox() : null;
  f.setAttribute("data-rendered", s && r.width > 50 && r.height > 50 && b.width > 10 && b.height > 10 ? "yes"
                 : s ? "drawn " + r.width + " x " + r.height : "no svg");
}
for (const i of document.images) if (!i.complete || i.naturalWidth === 0) i.setAttribute("data-broken", "yes");
document.body.setAttribute("data-probe", "done");
