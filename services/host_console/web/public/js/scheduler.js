// Redraws coalesced into one animation frame: a part (header, tiles, ...) is marked dirty by
// schedule() and drawn once in the next frame by the renderer app.js registered for it.

const renderers = [];  // {part, draw, ready}, in drawing order
const dirty = new Set();
let frameRequested = false;

/**
 * Registers how `part` is drawn; parts are drawn in the order they are registered. A part
 * whose `ready()` is false stays dirty until a frame in which it is.
 */
export function onRender(part, draw, ready = () => true) {
  renderers.push({ part, draw, ready });
}

/** Coalesces every redraw into one animation frame. */
export function schedule(part) {
  dirty.add(part);
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame(render);
}

function render() {
  frameRequested = false;
  for (const { part, draw, ready } of renderers) {
    if (dirty.has(part) && ready()) { dirty.delete(part); draw(); }
  }
}
