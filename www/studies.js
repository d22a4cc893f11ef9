// The Studies tab's wiring: one worker pool, progress bar, Cancel and status for its studies.
// The studies are the parameter sweep, the sliding drilling limit with its buckling check, the
// rig data (broomstick, friction calibration, the limit's odds) and the oscillator design search
// (studies/sweep.js, studies/limit.js, studies/rig.js, studies/design.js). Every study starts from the case in the editor (a copy taken when its
// button is pressed) and spreads its runs over one pool of solver workers (as many as the machine
// has cores, 2 to 8) with one progress bar and one Cancel. Charts are drawn on the main thread
// (plotters measures text through window()). Text from the case is only ever set with textContent.
import { download, fileStem } from './exporter.js';
import { WorkerPool } from './jobs.js';
import { problemsText } from './solver.js';
import { DesignStudy } from './studies/design.js';
import { StudyInputs } from './studies/inputs.js';
import { LimitStudy } from './studies/limit.js';
import { RigStudy } from './studies/rig.js';
import { SweepStudy } from './studies/sweep.js';

// The digests of the sweeps' runs, by case (its JSON), the most recent DIGESTS_KEPT: a run is
// the same to the bit for the same case (tests/properties.rs), and one page holds one build of
// the solver, so a case run before need not run again.
const DIGESTS_KEPT = 500;

export class Studies {
  /**
   * @param app {getCase(), getSystem(), getResults(), runBlockReason(), applyEdit(case, words)}
   */
  constructor(app) {
    this.app = app;
    this.pool = new WorkerPool(); // its workers start when first used
    this.job = null; // {controller, what}
    /** @type {Map<string, object>} */
    this.digests = new Map();
    this.$ = (id) => document.getElementById(id);
    this.inputs = new StudyInputs({ system: () => this.system, changed: () => this.updateButtons() });
    this.sweepStudy = new SweepStudy(this);
    this.limitStudy = new LimitStudy(this);
    this.designStudy = new DesignStudy(this);
    this.rigStudy = new RigStudy(this);
    this.$('study-cancel').addEventListener('click', () => this.cancel());
    const save = (obj, what) =>
      download(new Blob([`${JSON.stringify(obj, null, 2)}\n`], { type: 'application/json' }), `${fileStem(obj.case.name)}-${what}.json`);
    this.$('sweep-save').addEventListener('click', () => save(this.sweepStudy.studyFile(), 'study'));
    this.$('design-save').addEventListener('click', () => save(this.designStudy.designFile(), 'design'));
    this.render();
  }

  get system() {
    return this.app.getSystem();
  }

  /** The digest of a sweep's run of this case (JSON.stringify of it) done before, or null. */
  knownDigest(key) {
    const d = this.digests.get(key);
    if (!d) return null;
    // The most recently used are kept longest.
    this.digests.delete(key);
    this.digests.set(key, d);
    return d;
  }

  keepDigest(key, digest) {
    this.digests.set(key, digest);
    if (this.digests.size > DIGESTS_KEPT) this.digests.delete(this.digests.keys().next().value);
  }

  /** The last sweep, sliding-limit search and design search (null before the first). */
  get sweep() {
    return this.sweepStudy.current;
  }

  get limit() {
    return this.limitStudy.current;
  }

  get design() {
    return this.designStudy.current;
  }

  /** Rebuild the setup inputs (after a unit switch); values are kept in SI. */
  render() {
    this.inputs.clear();
    this.sweepStudy.renderSetup();
    this.limitStudy.renderSetup();
    this.designStudy.renderSetup();
    this.rigStudy.renderSetup();
    this.updateButtons();
    this.sweepStudy.render();
    this.limitStudy.render();
    this.drawBuckling();
    this.designStudy.render();
    this.rigStudy.render();
  }

  /** The buckling check of the current results (after a run on the Calculator tab). */
  drawBuckling() {
    this.limitStudy.drawBuckling();
  }

  blockReason() {
    if (this.job) return 'A study is running.';
    const caseReason = this.app.runBlockReason();
    if (caseReason) return `Fix the case first (Calculator tab): ${caseReason.replace(/^Run is off: /, '')}`;
    const bad = this.inputs.first();
    if (bad) {
      const [k, m] = bad;
      return `Fix the study inputs first (${this.inputs.labelOf(k)}: ${m}).`;
    }
    return '';
  }

  updateButtons() {
    const reason = this.blockReason();
    for (const id of ['sweep-run', 'limit-run', 'design-run', 'rig-run', 'rig-calibrate', 'odds-run']) this.$(id).disabled = !!reason;
    this.$('study-reason').textContent = this.job ? '' : reason;
  }

  // -------------------------------------------------------------- running

  begin(what, text) {
    const controller = new AbortController();
    this.job = { controller, what };
    document.body.dataset.studyState = 'running';
    document.body.dataset.study = what;
    this.$('study-cancel').disabled = false;
    this.$('study-progress-box').hidden = false;
    this.setProgress(0, text);
    this.setStatus(text);
    this.updateButtons();
    return controller;
  }

  end(state, text) {
    this.job = null;
    document.body.dataset.studyState = state;
    this.$('study-cancel').disabled = true;
    this.$('study-progress-box').hidden = true;
    this.setStatus(text);
    this.updateButtons();
  }

  /** fraction null: indeterminate (a search gives no progress). */
  setProgress(fraction, text) {
    const bar = this.$('study-progress');
    if (fraction === null) bar.removeAttribute('value');
    else bar.value = fraction;
    this.$('study-progress-text').textContent = text;
    // The Paper view shows a study it started with its own progress line.
    this.onProgress?.(fraction, text);
  }

  setStatus(text) {
    this.$('study-status').textContent = text;
  }

  cancel() {
    if (!this.job) return;
    this.job.controller.abort();
    this.pool?.terminate();
    this.end('cancelled', 'Study cancelled.');
  }

  /**
   * Run cases on the pool; progress over all of them; onResult(i, result) as each finishes
   * (`digestOnly`: each result only `{digest}`).
   */
  async runCases(cases, controller, { onResult, onError, label, digestOnly = false }) {
    const fractions = new Float64Array(cases.length);
    let done = 0;
    const t0 = performance.now();
    const update = () => {
      if (this.job?.controller !== controller) return;
      let sum = 0;
      for (const f of fractions) sum += f;
      const f = cases.length ? sum / cases.length : 1;
      const elapsed = (performance.now() - t0) / 1000;
      const left = f > 0.03 ? (elapsed * (1 - f)) / f : NaN;
      this.setProgress(
        f,
        `${label}: ${done} of ${cases.length} runs done · ${Math.floor(f * 100)} %${Number.isFinite(left) ? ` · ${left < 1 ? '<1' : Math.round(left)} s left` : ''}`,
      );
    };
    await this.pool.map(
      cases,
      (w, c, i) =>
        w.run(c, {
          signal: controller.signal,
          digestOnly,
          onProgress: (p) => {
            fractions[i] = p.fraction;
            update();
          },
        }),
      {
        signal: controller.signal,
        onResult: (i, r) => {
          fractions[i] = 1;
          done++;
          update();
          onResult(i, r);
        },
        onError: (i, e) => {
          fractions[i] = 1;
          done++;
          update();
          onError(i, e);
        },
      },
    );
    return performance.now() - t0;
  }

  failed(e, what) {
    if (e?.name === 'AbortError') return;
    console.error(`SlideLab ${what} failed:`, e?.message || e);
    this.end('failed', `The ${what} failed: ${problemsText(e)}`);
  }

  /** Called when the tab is shown or the window resized: draw what is there. */
  shown() {
    this.updateButtons();
    this.sweepStudy.render();
    this.drawBuckling();
    this.designStudy.render();
    this.rigStudy.shown();
  }
}
