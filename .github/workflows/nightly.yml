# The nightly accuracy report: N shards of `surfbench run cases`, merged, compared with the
# committed baseline, recorded in the run history (kept as a cache), and uploaded as an
# artifact. Fails on regressions. `make nightly-local SHARDS=N` runs the same steps locally.
name: nightly

on:
  schedule:
    - cron: "17 2 * * *"
  workflow_dispatch:

permissions:
  contents: read

env:
  SHARDS: 4
  CARGO_TERM_COLOR: never

jobs:
  shard:
    runs-on: ubuntu-latest
    # Debian bookworm, as .ci/deps expects: Embree 3, Boost 1.81, GSL 2.7 from its packages.
    container: rust:1-bookworm
    strategy:
      fail-fast: false
      matrix:
        k: [1, 2, 3, 4]
    steps:
      - uses: actions/checkout@v4
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
      - name: Install what is missing
        run: apt-get update -qq && bash .ci/deps
      - name: Build
        run: cargo build --release --locked && make plugins
      - name: Run shard ${{ matrix.k }} of ${{ env.SHARDS }}
        # Exit 1 (a failing check) is judged after the merge; exit 2 (bad input) fails here.
        run: |
          status=0
          ./target/release/surfbench run cases --shard "${{ matrix.k }}/$SHARDS" --out "shard-${{ matrix.k }}" --quiet || status=$?
          if [ "$status" -gt 1 ]; then exit "$status"; fi
      - uses: actions/upload-artifact@v4
        with:
          name: shard-${{ matrix.k }}
          path: shard-${{ matrix.k }}
          include-hidden-files: true
          retention-days: 3

  # The certified reference's two paths on every shipped case write the same tables (the
  # filtered path is what the shards use; `--reference exact` is the cross-check).
  reference-check:
    runs-on: ubuntu-latest
    container: rust:1-bookworm
    steps:
      - uses: actions/checkout@v4
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
      - name: Install what is missing
        run: apt-get update -qq && bash .ci/deps
      - name: Filtered against exact, byte for byte
        run: make reference-check

  merge:
    needs: shard
    runs-on: ubuntu-latest
    container: rust:1-bookworm
    steps:
      - uses: actions/checkout@v4
        with:
          fetch-depth: 0
      - name: Trust the checkout (the container runs as another user than the runner)
        run: git config --global --add safe.directory "$GITHUB_WORKSPACE"
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
      - name: Install what is missing
        run: apt-get update -qq && bash .ci/deps
      - name: Build
        run: cargo build --release --locked
      - uses: actions/download-artifact@v4
        with:
          pattern: shard-*
      - name: Restore the run history
        uses: actions/cache/restore@v4
        with:
          path: reports/history.sqlite
          key: surfbench-history-${{ github.run_id }}
          restore-keys: surfbench-history-
      - name: Merge, compare with the baseline, record the history
        id: merge
        run: |
          mkdir -p reports
          status=0
          ./target/release/surfbench merge shard-* --out reports/latest --baseline reports/baseline --history reports/history.sqlite || status=$?
          ./target/release/surfbench history steps --db reports/history.sqlite > reports/latest/steps.txt || true
          echo "status=$status" >> "$GITHUB_OUTPUT"
          if [ -f reports/latest/compare.md ]; then cat reports/latest/compare.md >> "$GITHUB_STEP_SUMMARY"; fi
      - name: Save the run history
        if: always()
        uses: actions/cache/save@v4
        with:
          path: reports/history.sqlite
          key: surfbench-history-${{ github.run_id }}
      - uses: actions/upload-artifact@v4
        if: always()
        with:
          name: surfbench-report
          path: |
            reports/latest
            reports/history.sqlite
          include-hidden-files: true
      - name: Fail on regressions
        if: steps.merge.outputs.status != '0'
        run: |
          echo "surfbench: the merged report failed (exit ${{ steps.merge.outputs.status }}): see compare.md in the artifact"
          exit 1
