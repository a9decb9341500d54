"""The two input widgets of every page: a number field and a size-checked file upload.

Both are small Panel ``JSComponent`` s (plain JavaScript served by the app itself, no
build step, nothing fetched from elsewhere):

:class:`NumberField`
    A text box with spinner buttons that sends the text exactly as typed (on Enter, on
    leaving the field or on a spinner click). Bokeh's numeric input drops what it cannot
    parse as the student types (``abc``, ``nan``, ``inf`` vanish without a word, an
    emptied field becomes "NaN"); here the server parses the text and the state names the
    problem next to the field, with the field's label and unit.
:class:`UploadField`
    A labelled file chooser that refuses a file over its size limit in the browser,
    before anything is sent (a large upload otherwise closes the websocket), and shows
    the message next to the field. An empty file is sent (and refused by the state with a
    message) rather than ignored.
"""

from __future__ import annotations

import base64
import binascii

import param
from panel.custom import JSComponent
from panel.widgets import FileDownload

from vdlab.gui.colours import ERROR_COLOUR, MUTED_COLOUR
from vdlab.gui.fields import number_text

__all__ = ["Download", "NumberField", "UploadField", "number_text"]

# No ``:host`` display rule here: Bokeh hides a view (``visible=False``) with a
# ``:host { display: none; }`` stylesheet that a later ``:host`` rule would override.
_FIELD_CSS = f"""
.vdlab-field {{ display: flex; flex-direction: column; font-size: 14px; }}
.vdlab-field label {{ margin-bottom: 3px; color: #202124; }}
.vdlab-field .help {{ color: {MUTED_COLOUR}; cursor: help; margin-left: 4px;
  border: 1px solid #C8CCD0; border-radius: 50%; font-size: 11px; padding: 0 4px; }}
.vdlab-field .box {{ display: flex; }}
.vdlab-field input[type=text] {{ flex: 1; min-width: 0; height: 30px; box-sizing: border-box;
  border: 1px solid #C8CCD0; border-radius: 4px 0 0 4px; padding: 0 8px;
  font: inherit; background: white; }}
.vdlab-field input[type=text]:focus {{ outline: 2px solid #66A3D9; outline-offset: -1px; }}
.vdlab-field.bad input[type=text] {{ border-color: {ERROR_COLOUR}; }}
.vdlab-field .spin {{ display: flex; flex-direction: column; }}
.vdlab-field .spin button {{ height: 15px; width: 24px; padding: 0; font-size: 9px;
  line-height: 13px; border: 1px solid #C8CCD0; border-left: none; background: #F6F7F9;
  cursor: pointer; color: #3C4043; }}
.vdlab-field .spin button:first-child {{ border-radius: 0 4px 0 0; border-bottom: none; }}
.vdlab-field .spin button:last-child {{ border-radius: 0 0 4px 0; }}
.vdlab-field .spin button:hover {{ background: #E8EAED; }}
.vdlab-error-text {{ color: {ERROR_COLOUR}; font-size: 13px; margin-top: 2px; }}
"""


class NumberField(JSComponent):
    """A number field that sends what the student typed (``text``) for the server to check.

    Parameters
    ----------
    label : str
        Label shown above the box, with its unit (``"Mass m [kg]"``).
    text : str
        The committed text: set by the browser on Enter, focus loss or a spinner click,
        and by the server to show a value.
    step : float
        What a spinner click or an arrow key adds or subtracts (only when the text is a
        finite number; otherwise it is left for the server to report).
    description : str
        One-line help, shown when the mouse rests on the ``?``.
    message : str
        Set by the server: why the text is refused, shown under the box (and the box
        outlined); "" when the text is good. Drawn inside the component, so a message that
        comes or goes does not make the browser lay out the whole page again.
    commits : int
        Incremented by the browser on every commit, so that committing the same text again
        (Enter pressed twice) still reaches the server.
    """

    label = param.String(default="")
    text = param.String(default="")
    step = param.Number(default=1.0)
    description = param.String(default="")
    message = param.String(default="")
    commits = param.Integer(default=0)

    # Panel holds every browser event 50 ms (``Syncable._debounce``) to merge bursts; a
    # field only commits on Enter, focus loss or a spinner click and the pages merge
    # bursts of runs themselves, so the hold only delayed every redraw by 50 ms.
    _debounce = 0

    _stylesheets = [_FIELD_CSS]

    _esm = """
    function stepped(text, step, sign) {
      const number = Number(String(text).trim());
      if (String(text).trim() === "" || !Number.isFinite(number)) { return null; }
      const next = number + sign * step;
      return String(Number(next.toPrecision(12)));
    }
    export function render({ model }) {
      const root = document.createElement("div");
      root.className = "vdlab-field";
      const label = document.createElement("label");
      const input = document.createElement("input");
      input.type = "text";
      input.setAttribute("inputmode", "decimal");
      input.autocomplete = "off";
      input.spellcheck = false;
      const id = "vdlab-" + Math.random().toString(36).slice(2);
      input.id = id;
      label.htmlFor = id;
      const update_label = () => {
        label.textContent = model.label;
        if (model.description) {
          const help = document.createElement("span");
          help.className = "help";
          help.textContent = "?";
          help.title = model.description;
          label.appendChild(help);
        }
        input.setAttribute("aria-label", model.label);
      };
      update_label();
      input.value = model.text;
      const commit = (text) => {
        input.value = text;
        model.text = text;
        model.commits = model.commits + 1;
      };
      input.addEventListener("change", () => commit(input.value));
      input.addEventListener("keydown", (event) => {
        if (event.key === "Enter" && input.value === model.text) {
          commit(input.value);  // the same text again: still a commit
        } else if (event.key === "ArrowUp" || event.key === "ArrowDown") {
          const next = stepped(input.value, model.step, event.key === "ArrowUp" ? 1 : -1);
          if (next !== null) { event.preventDefault(); commit(next); }
        }
      });
      const box = document.createElement("div");
      box.className = "box";
      const spin = document.createElement("div");
      spin.className = "spin";
      for (const [sign, glyph, name] of [[1, "▲", "increase"], [-1, "▼", "decrease"]]) {
        const button = document.createElement("button");
        button.type = "button";
        button.tabIndex = -1;
        button.textContent = glyph;
        button.setAttribute("aria-label", name);
        button.className = name;
        button.addEventListener("click", () => {
          const next = stepped(input.value, model.step, sign);
          if (next !== null) { commit(next); }
        });
        spin.appendChild(button);
      }
      box.append(input, spin);
      const message = document.createElement("div");
      message.className = "vdlab-error-text";
      message.id = id + "-message";
      message.setAttribute("role", "alert");
      input.setAttribute("aria-describedby", message.id);
      root.append(label, box, message);
      const update_message = () => {
        const bad = Boolean(model.message);
        message.textContent = bad ? "⚠ " + model.message : "";
        message.style.display = bad ? "" : "none";
        root.classList.toggle("bad", bad);
        input.setAttribute("aria-invalid", bad ? "true" : "false");
      };
      update_message();
      model.on("text", () => { if (input.value !== model.text) { input.value = model.text; } });
      model.on("label", update_label);
      model.on("description", update_label);
      model.on("message", update_message);
      return root;
    }
    """


class UploadField(JSComponent):
    """A labelled file chooser that checks the file's size in the browser before sending.

    Parameters
    ----------
    label : str
        What the file is, shown above the button (e.g. "Steer history (CSV)").
    accept : str
        The file types offered (``".csv,text/csv"``).
    max_bytes : int
        Largest file accepted [bytes]; a larger one is refused in the browser, with the
        message under the field, and nothing is sent.
    filename, data : str
        Name and base64 content of the last accepted file (set by the browser).
    uploads : int
        Incremented by the browser after each accepted file; watch it to read the file
        (the same file chosen twice still counts).
    refused : str
        The browser's message for the last refused file ("" once a file is accepted).
    """

    label = param.String(default="")
    accept = param.String(default="")
    max_bytes = param.Integer(default=0)
    filename = param.String(default="")
    data = param.String(default="")
    uploads = param.Integer(default=0)
    refused = param.String(default="")
    description = param.String(default="")

    _stylesheets = [
        _FIELD_CSS
        + """
.vdlab-upload { display: flex; flex-direction: column; font-size: 14px; }
.vdlab-upload label { margin-bottom: 3px; }
.vdlab-upload input[type=file] { font: inherit; font-size: 13px; max-width: 100%; }
"""
    ]

    _esm = """
    function size_text(bytes) {
      if (bytes >= 1024 * 1024) { return (bytes / (1024 * 1024)).toFixed(1) + " MiB"; }
      if (bytes >= 1024) { return (bytes / 1024).toFixed(0) + " KiB"; }
      return bytes + " bytes";
    }
    export function render({ model }) {
      const root = document.createElement("div");
      root.className = "vdlab-upload";
      const id = "vdlab-" + Math.random().toString(36).slice(2);
      const label = document.createElement("label");
      label.htmlFor = id;
      label.textContent = model.label;
      if (model.description) { label.title = model.description; }
      const input = document.createElement("input");
      input.type = "file";
      input.id = id;
      input.accept = model.accept;
      input.setAttribute("aria-label", model.label);
      const message = document.createElement("div");
      message.className = "vdlab-error-text vdlab-upload-refused";
      message.style.display = "none";
      const show = (text) => {
        message.textContent = text ? "⚠ " + text : "";
        message.style.display = text ? "" : "none";
      };
      input.addEventListener("change", () => {
        const file = input.files && input.files[0];
        if (!file) { return; }
        if (model.max_bytes > 0 && file.size > model.max_bytes) {
          const text = `${model.label}: file '${file.name}' has ${size_text(file.size)}; ` +
            `at most ${size_text(model.max_bytes)} is accepted. Nothing was sent.`;
          show(text);
          model.refused = text;
          input.value = "";
          return;
        }
        show("");
        const reader = new FileReader();
        reader.onload = () => {
          const url = String(reader.result);
          const comma = url.indexOf(",");
          model.refused = "";
          model.filename = file.name;
          model.data = comma >= 0 ? url.slice(comma + 1) : "";
          model.uploads = model.uploads + 1;
          input.value = "";
        };
        reader.onerror = () => show(`${model.label}: the browser could not read '${file.name}'.`);
        reader.readAsDataURL(file);
      });
      root.append(label, input, message);
      model.on("label", () => { label.textContent = model.label; });
      return root;
    }
    """

    def __init__(self, **params):
        params.setdefault("margin", (5, 10))
        super().__init__(**params)

    def content(self) -> bytes | None:
        """The last accepted file's bytes (None if the data are not valid base64)."""
        try:
            return base64.b64decode(self.data, validate=True)
        except (binascii.Error, ValueError):
            return None


class Download(FileDownload):
    """A ``FileDownload`` whose callback may return None: then nothing is sent (the
    callback has shown why next to the button), instead of an empty file."""

    def _sync_data(self, fileobj):
        if fileobj is None:
            return
        super()._sync_data(fileobj)
