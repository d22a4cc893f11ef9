// The Studies tab's setup inputs: number, list and choice inputs bound to SI, and their errors.
import { el } from '../dom.js';
import { parseList, readNumber, shownText, unitOf } from '../numbers.js';

export class StudyInputs {
  /**
   * @param {{system: () => string, changed: () => void}} host  the unit system shown, and what
   *   to call when an input's error appears or goes
   */
  constructor(host) {
    this.host = host;
    /** key → message of every input whose value cannot be used */
    this.errors = new Map();
    /** key → the words that name the input in a message ("Parameter 1, Count") */
    this.labels = new Map();
  }

  /** The name of an input in a message: its label, with the parameter it belongs to. */
  labelOf(key) {
    const label = this.labels.get(key) || key;
    const p = /^p(\d)-/.exec(key);
    return p ? `Parameter ${Number(p[1]) + 1}, ${label}` : label;
  }

  get system() {
    return this.host.system();
  }

  /** Forget the errors of the inputs whose key passes `test` (all of them without one). */
  clear(test = () => true) {
    for (const key of [...this.errors.keys()]) if (test(key)) this.errors.delete(key);
  }

  /** The first input error as [key, message], or null. */
  first() {
    return this.errors.size ? [...this.errors][0] : null;
  }

  /** A labelled number input bound to `get`/`set` in SI; a bad value shows its message. */
  num(key, label, kind, get, set, { integer = false, min = null, max = null, title = '' } = {}) {
    const id = `study-${key}`;
    this.labels.set(key, label);
    const input = el('input', {
      type: 'text',
      id,
      class: 'num',
      inputmode: 'decimal',
      autocomplete: 'off',
      title,
      value: shownText(kind, this.system, get()),
    });
    const error = el('span', { class: 'field-error', id: `${id}-err`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', error.id);
    input.addEventListener('input', () => {
      const { si, error: msg = '' } = readNumber(input.value, { kind, system: this.system, integer, min, max });
      this.setError(key, input, error, msg);
      if (!msg) set(si);
    });
    return this.shell(id, label, title, input, error, unitOf(kind, this.system));
  }

  /** A labelled list input ("a, b, c") bound in SI. */
  list(key, label, kind, get, set, { integer = false, title = '' } = {}) {
    const id = `study-${key}`;
    this.labels.set(key, label);
    const input = el('input', {
      type: 'text',
      id,
      autocomplete: 'off',
      title,
      value: get()
        .map((v) => shownText(kind, this.system, v))
        .join(', '),
    });
    const error = el('span', { class: 'field-error', id: `${id}-err`, 'aria-live': 'polite' });
    input.setAttribute('aria-describedby', error.id);
    input.addEventListener('input', () => {
      let msg = '';
      let values = [];
      try {
        const nums = parseList(input.value);
        if (!nums.length) msg = 'at least one value is needed';
        else if (integer && nums.some((x) => !Number.isInteger(x) || x < 0)) msg = 'whole numbers are needed';
        for (const x of nums) {
          if (msg) break;
          const read = readNumber(String(x), { kind, system: this.system });
          if (read.error) msg = read.error;
          else values.push(read.si);
        }
      } catch (e) {
        msg = e.message;
      }
      if (msg) values = [];
      this.setError(key, input, error, msg);
      if (!msg) set(values);
    });
    return this.shell(id, label, title, input, error, unitOf(kind, this.system));
  }

  /** A labelled choice. `options`: [value, text] pairs. */
  select(key, label, options, value, onChange) {
    const id = `study-${key}`;
    const select = el('select', { id });
    for (const [v, text] of options) select.append(el('option', { value: v, text }));
    select.value = value;
    select.addEventListener('change', () => onChange(select.value));
    return el(
      'div',
      { class: 'field' },
      el('label', { for: id, text: label }),
      el('div', { class: 'input-wrap' }, select),
      el('span', { class: 'field-error' }),
    );
  }

  shell(id, label, title, input, error, unit) {
    return el(
      'div',
      { class: 'field' },
      el('label', { for: id, title, text: label }),
      el('div', { class: 'input-wrap' }, input, unit ? el('span', { class: 'unit', text: unit }) : null),
      error,
    );
  }

  /** Show (or clear, with '') an input's error and tell the host. */
  setError(key, input, error, msg) {
    error.textContent = msg;
    if (msg) {
      this.errors.set(key, msg);
      input.setAttribute('aria-invalid', 'true');
      input.classList.add('invalid');
    } else {
      this.errors.delete(key);
      input.removeAttribute('aria-invalid');
      input.classList.remove('invalid');
    }
    this.host.changed();
  }
}
