// The editor's field help: the schema's description of a field (editor.js `describe`) as a
// line under the field, shown while the field has the focus (a tap on a phone focuses it too),
// and the field's accessible description (aria-describedby) together with its error, if any.
// The description stays the input's tooltip as well.

/** Gives `input` a help line with `text` (or updates it). */
export function attachHelp(input, text) {
  if (!text || !input.id) return;
  const container = input.closest('.field');
  if (!container) return;
  const id = `${input.id}-help`;
  let line = container.querySelector(`#${CSS.escape(id)}`);
  if (!line) {
    line = document.createElement('p');
    line.className = 'field-help';
    line.id = id;
    line.hidden = true;
    container.append(line);
  }
  line.textContent = text;
  input.dataset.help = id;
  describedBy(input);
}

/**
 * Sets an input's aria-describedby to its help line and its error message (`errorId`, or
 * none), in that order.
 */
export function describedBy(input, errorId = null) {
  const ids = [input.dataset.help, errorId].filter(Boolean);
  if (ids.length) input.setAttribute('aria-describedby', ids.join(' '));
  else input.removeAttribute('aria-describedby');
}

/** Shows the help of the field that has the focus in `form`, and only that one. */
export function followFocus(form) {
  const show = (target, visible) => {
    const line = helpOf(target);
    if (line) line.hidden = !visible;
  };
  form.addEventListener('focusin', (event) => show(event.target, true));
  form.addEventListener('focusout', (event) => show(event.target, false));
}

function helpOf(target) {
  // A slider shows its number input's help.
  const input = target.dataset?.sliderFor ? target.ownerDocument.getElementById(target.dataset.sliderFor) : target;
  const id = input?.dataset?.help;
  return id ? input.ownerDocument.getElementById(id) : null;
}
