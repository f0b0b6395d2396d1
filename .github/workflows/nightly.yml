# Nightly: the full reproduction of the paper (validation cases, the three Section 4 studies on
# their full grids, Figs. 5-18, results/REPRODUCTION.md), kept as an artifact. It fails when a
# published number leaves its tolerance (exit 1 of `sweep reproduce`); failing textual claims
# are findings written into the report, not failures.
name: nightly reproduction

on:
  schedule:
    - cron: "17 3 * * *"   # 03:17 UTC every night
  workflow_dispatch: {}

permissions:
  contents: read

jobs:
  reproduce:
    runs-on: ubuntu-latest
    timeout-minutes: 60
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: Swatinem/rust-cache@v2
      - name: Tests (the README's test command)
        run: cargo test --workspace --release --locked
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: Take-off state handed to RocketPy (issue 12)
        # Makes target/rocketpy-venv, pip install rocketpy, launches a motor-file launch and
        # checks RocketPy's Flight starts from our initial_solution; exit 1 if a check fails.
        run: python3 scripts/rocketpy_handoff.py
      - name: Full reproduction
        # --force: start the studies over, so the night's tables come from tonight's solver.
        run: scripts/reproduce.sh --force --quiet
      - name: Verdicts that changed against the committed report
        if: always()
        # The report depends only on the results (no dates), so any change is a change of a
        # number or a verdict; list the changed verdict and table lines in the job summary.
        run: |
          {
            echo "## Reproduction: changes against the committed results/REPRODUCTION.md"
            echo '```diff'
            git diff -U0 -- results/REPRODUCTION.md | grep -E '^[-+](### |\| )' || echo "(no change)"
            echo '```'
          } >> "$GITHUB_STEP_SUMMARY"
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: reproduction-${{ github.run_number }}
          path: |
            results/
            !results/**/points.jsonl
          retention-days: 30
