"""The page's link to its browser: the saved-session cookie, the inputs in the address
bar, and what happens when the connection to the server is lost.

:class:`BrowserLink` is an invisible Panel ``JSComponent`` placed once on every page:

- it keeps the browser's id (:mod:`vdlab.gui.store`) in a cookie, so that a reload, a
  closed tab or a server restart finds the saved session again;
- it writes the inputs of the page into the address bar's query string
  (``?speed=25&steer_deg=2``) with ``history.replaceState``, so the address always
  reproduces the experiment (copy it to a classmate, an instructor or a bug report) and
  the browser's Back button is not filled with every run;
- it keeps BokehJS from rewriting a style sheet with the text it already has
  (:data:`KEEP_UNCHANGED_STYLE_SHEETS`);
- when the websocket closes (a server restart, a dropped network) it shows a banner
  across the top of the page and polls the server; as soon as the server answers it
  reloads the page, which brings the saved session back. Bokeh's own reconnection to the
  old server session is switched off (:func:`configure_document`): after a server restart
  that session no longer exists, and a page reconnected to a new, empty one would
  silently ignore every input.
"""

from __future__ import annotations

import param
from panel.custom import JSComponent

from vdlab.gui.colours import ERROR_COLOUR
from vdlab.gui.store import COOKIE_NAME, KEEP_DAYS

RECONNECT_POLL_MS = 1500
"""How often a page that lost its server asks whether it is back [ms]."""
QUERY_DELAY_MS = 250
"""The address bar is written this long after the last run's query [ms]: Chromium's
``history.replaceState`` took 10-17 ms of the page's main thread, which in the run's own
message delayed painting its plots."""


KEEP_UNCHANGED_STYLE_SHEETS = """
(() => {
  const dom = window.Bokeh?.require?.("core/dom");
  const proto = dom?.InlineStyleSheet?.prototype;
  if (proto === undefined || typeof proto._update !== "function" || proto._vdlab_kept) {
    return;
  }
  const update = proto._update;
  proto._update = function (css) {
    if (this.el.textContent !== css) { update.call(this, css); }
  };
  proto._vdlab_kept = true;
})();
"""
"""Browser code run once per page: BokehJS (3.9) rewrites the position style sheet of
every renderer of a figure on each of its paints, mostly with unchanged text; Chromium then
re-parses each sheet and recalculates the styles of its shadow root before the next
frame. With about 60 renderers on the cornering page that was 22 style recalculations per
run and a third of the browser's time of a redraw (docs/gui.md); a sheet whose text does
change is still written."""


class BrowserLink(JSComponent):
    """Invisible: the session cookie, the address bar's query and the connection banner.

    Parameters
    ----------
    browser_id : str
        The id to keep in the cookie ("" keeps none: ``vdlab gui --no-persist``).
    query : str
        The query string of the page's inputs, without the ``?``.
    """

    browser_id = param.String(default="")
    query = param.String(default="")
    keep_days = param.Number(default=KEEP_DAYS)

    _esm = f"""
    {KEEP_UNCHANGED_STYLE_SHEETS}
    const COOKIE = "{COOKIE_NAME}";
    function banner() {{
      let el = document.querySelector(".vdlab-connection-banner");
      if (el === null) {{
        el = document.createElement("div");
        el.className = "vdlab-connection-banner";
        el.setAttribute("role", "alert");
        el.style.cssText = "position:fixed;top:0;left:0;right:0;z-index:10000;" +
          "padding:10px 16px;background:{ERROR_COLOUR};color:white;font:15px system-ui," +
          "sans-serif;text-align:center;box-shadow:0 2px 6px rgba(0,0,0,.3)";
        el.textContent = "The connection to the vdlab server was lost. Reconnecting… " +
          "Your inputs and runs are saved and come back when the page reloads.";
        document.body.appendChild(el);
      }}
      return el;
    }}
    function poll() {{
      fetch(window.location.href, {{cache: "no-store"}}).then((response) => {{
        if (response.ok) {{ window.location.reload(); }}
        else {{ setTimeout(poll, {RECONNECT_POLL_MS}); }}
      }}).catch(() => setTimeout(poll, {RECONNECT_POLL_MS}));
    }}
    export function render({{ model, view }}) {{
      const el = document.createElement("span");
      el.className = "vdlab-browser-link";
      el.style.display = "none";
      const set_cookie = () => {{
        if (model.browser_id) {{
          const age = Math.round(model.keep_days * 86400);
          document.cookie = `${{COOKIE}}=${{model.browser_id}}; path=/; max-age=${{age}}; ` +
            "SameSite=Strict";
        }}
      }};
      const write_query = () => {{
        const search = model.query ? "?" + model.query : "";
        if (window.location.search !== search) {{
          const url = window.location.pathname + search + window.location.hash;
          window.history.replaceState(window.history.state, "", url);
        }}
      }};
      let pending = null;
      const set_query = () => {{
        clearTimeout(pending);
        pending = setTimeout(write_query, {QUERY_DELAY_MS});
      }};
      set_cookie();
      if (model.query) {{ write_query(); }}
      model.on("browser_id", set_cookie);
      model.on("query", set_query);
      let lost = false;
      const document_ = view.model.document;
      if (document_ != null) {{
        document_.on_event("connection_lost", () => {{
          if (lost) {{ return; }}
          lost = true;
          banner();
          setTimeout(poll, {RECONNECT_POLL_MS});
        }});
      }}
      return el;
    }}
    """


def configure_document(document) -> None:
    """Switch off Bokeh's own reconnection and its notice for ``document`` (the page's
    :class:`BrowserLink` shows its banner and reloads instead)."""
    config = getattr(document, "config", None)
    if config is None:
        return
    config.reconnect_session = False
    config.notify_connection_status = False
