// Records, on the page's root element, what a browser check of the built site reads
// (scripts/docs opens pages in headless Chromium and reads these attributes from the
// DOM): how many images failed to load, and how many formulas MathJax typeset.
window.addEventListener("load", function () {
  var root = document.documentElement;
  var images = Array.prototype.slice.call(document.images);
  root.dataset.images = String(images.length);
  root.dataset.brokenImages = String(images.filter(function (img) {
    return !img.complete || img.naturalWidth === 0;
  }).length);
  var done = function () {
    root.dataset.mathRendered = String(document.querySelectorAll("mjx-container").length);
  };
  if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
    MathJax.startup.promise.then(done, function () { root.dataset.mathError = "1"; });
  } else {
    done();
  }
});
