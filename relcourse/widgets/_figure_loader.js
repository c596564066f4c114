// Front end of relcourse's explorer figures (an anywidget ES module of a few kB).
//
// anywidget delivers a model's messages only if its ES module is loaded and initialised
// within 2 s of the model's creation, and drops them all for good after that. plotly's own
// module (5 MB, plotly.js included) often misses that on a busy machine, and so can any
// module while the page is busy drawing. Therefore this loader
//  - initialises at once and imports plotly's module (the binary trait `_bundle`) in the
//    background, once per page, for every explorer figure;
//  - takes the kernel's edits of the figure (plotly's `_py2js_*` messages) from the
//    companion plain widget model `_channel`, which has no such deadline, keeps those that
//    arrive before plotly's module is ready and hands them to it in order;
//  - tells the kernel when it listens (the kernel then resends the whole figure if it
//    changed since the state this page started from).
// The figure's first state (`_widget_data`, `_widget_layout`) is complete: the kernel
// opens the widget only once every trace is set.

const CACHE = Symbol.for("relcourse.widgets.plotly-figure-module");
const QUIET = Symbol.for("relcourse.widgets.anywidget-deadline-quiet");

// anywidget rejects a model's `ready` promise 2 s after the model's creation if its module
// has not been initialised by then, and nothing handles that rejection: an "Uncaught (in
// promise)" error in the console, even though (for these figures, which need no anywidget
// message) the figure is drawn and updated once the module runs. Mark that one rejection
// handled; every other error still reaches the console.
if (!globalThis[QUIET]) {
  globalThis[QUIET] = true;
  globalThis.addEventListener?.("unhandledrejection", (event) => {
    const reason = event.reason;
    if (reason instanceof Error && reason.message === "[anywidget] Failed to initialize model.") {
      event.preventDefault();
      console.debug("[relcourse] anywidget's 2 s deadline passed; the figure loads anyway");
    }
  });
}

const PY2JS = new Set([
  "_py2js_addTraces", "_py2js_deleteTraces", "_py2js_moveTraces", "_py2js_restyle",
  "_py2js_relayout", "_py2js_update", "_py2js_animate", "_py2js_removeLayoutProps",
  "_py2js_removeTraceProps",
]);

function plotlyModule(model) {
  const cache = (globalThis[CACHE] ??= new Map());
  const key = model.get("_bundle_key");
  let promise = cache.get(key);
  if (!promise) {
    const url = URL.createObjectURL(new Blob([model.get("_bundle")], { type: "text/javascript" }));
    promise = import(/* webpackIgnore: true */ /* @vite-ignore */ url);
    promise.finally(() => URL.revokeObjectURL(url)).catch(() => cache.delete(key));
    cache.set(key, promise);
  }
  return promise;
}

function channelOf(model) {
  const ref = String(model.get("_channel") || "");
  return model.widget_manager.get_model(ref.replace(/^IPY_MODEL_/, ""));
}

export default () => {
  let figure = null;     // Promise of plotly's {initialize, render} for this model

  return {
    initialize({ model }) {
      const listeners = new Map();   // "change:_py2js_*" -> plotly's callbacks
      const held = [];               // edits that came before plotly's module
      let current = null;            // [name, value] of the edit being handed over
      let impl = null;

      const dispatch = (name, value) => {
        current = [name, value];
        try {
          for (const callback of listeners.get(`change:${name}`) ?? []) callback();
        } finally {
          current = null;
        }
      };

      // plotly's FigureModel and FigureView see this model: the figure's own state, and
      // the kernel's edits as they come from the channel.
      const view = {
        get: (key) => (PY2JS.has(key) ? (current && current[0] === key ? current[1] : null)
                                      : model.get(key)),
        set: (key, value) => model.set(key, value),
        on: (event, callback) => {
          if (PY2JS.has(event.replace(/^change:/, ""))) {
            if (!listeners.has(event)) listeners.set(event, []);
            listeners.get(event).push(callback);
          } else {
            model.on(event, callback);
          }
        },
        off: (event, callback) => {
          const list = listeners.get(event);
          if (list) {
            listeners.set(event, callback ? list.filter((c) => c !== callback) : []);
          } else {
            model.off(event, callback);
          }
        },
        send: (...args) => model.send(...args),
        save_changes: () => model.save_changes(),
        widget_manager: model.widget_manager,
      };

      const channel = channelOf(model).then((ch) => {
        for (const name of PY2JS) {
          ch.on(`change:${name}`, () => {
            const value = ch.get(name);
            if (value === null || value === undefined) return;
            if (impl) dispatch(name, value); else held.push([name, value]);
          });
        }
        model.send({ relcourse: "listening" });
        return ch;
      }).catch((err) => {
        // Without its channel the figure is still drawn, but hears no edits.
        console.error("[relcourse] the explorer figure's channel is missing", err);
      });

      // Not awaited: anywidget gives initialize() 2 s, plotly's module may need longer.
      figure = Promise.all([plotlyModule(model), channel]).then(([mod]) => {
        const widget = typeof mod.default === "function" ? mod.default() : mod.default;
        widget.initialize({ model: view });
        impl = widget;
        for (const [name, value] of held.splice(0)) dispatch(name, value);
        return widget;
      });
      figure.catch((err) => console.error("[relcourse] the explorer figure failed to load", err));
    },

    async render({ model, el }) {
      const widget = await figure;
      return widget.render({ model, el });
    },
  };
};
