# Wheels and the sdist of gripcore, and their publication on a version tag.
# Started from `maturin generate-ci github` (maturin 1.16), then cut to what gripcore ships:
# one abi3 wheel per platform (CPython 3.9 and later; free-threaded builds cannot load an
# abi3 extension, so none is built), manylinux2014 (glibc 2.17) on Linux, and a smoke test
# (install the wheel, run a short simulation) wherever the runner can execute the wheel.
name: Release

on:
  push:
    tags:
      - 'v*'
  pull_request:
    paths:
      - 'pyproject.toml'
      - 'Cargo.toml'
      - 'Cargo.lock'
      - '.github/workflows/release.yml'
  workflow_dispatch:

permissions:
  contents: read

env:
  SMOKE: >-
    import gripcore;
    r = gripcore.simulate(gripcore.Config().replace('sim.t_end', 0.2));
    assert r.q.shape[1] == 6, r.q.shape;
    print(gripcore.__version__, 'ok')

jobs:
  linux:
    runs-on: ${{ matrix.platform.runner }}
    strategy:
      fail-fast: false
      matrix:
        platform:
          - runner: ubuntu-22.04
            target: x86_64
          - runner: ubuntu-22.04-arm
            target: aarch64
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.9"
      - name: Build the abi3 wheel (manylinux2014, glibc 2.17)
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.platform.target }}
          args: --release --out dist
          sccache: ${{ !startsWith(github.ref, 'refs/tags/') }}
          manylinux: "2014"
      - name: Smoke test
        run: |
          python -m pip install dist/*.whl
          python -c "$SMOKE"
      - name: Upload wheels
        uses: actions/upload-artifact@v6
        with:
          name: wheels-linux-${{ matrix.platform.target }}
          path: dist

  windows:
    runs-on: windows-latest
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.13"
          architecture: x64
      - name: Build the abi3 wheel
        uses: PyO3/maturin-action@v1
        with:
          target: x64
          args: --release --out dist
          sccache: ${{ !startsWith(github.ref, 'refs/tags/') }}
      - name: Smoke test
        shell: bash
        run: |
          python -m pip install dist/*.whl
          python -c "$SMOKE"
      - name: Upload wheels
        uses: actions/upload-artifact@v6
        with:
          name: wheels-windows-x64
          path: dist

  macos:
    runs-on: ${{ matrix.platform.runner }}
    strategy:
      fail-fast: false
      matrix:
        platform:
          - runner: macos-15-intel
            target: x86_64
          - runner: macos-latest
            target: aarch64
    steps:
      - uses: actions/checkout@v6
      - uses: actions/setup-python@v6
        with:
          python-version: "3.9"
      - name: Build the abi3 wheel
        uses: PyO3/maturin-action@v1
        with:
          target: ${{ matrix.platform.target }}
          args: --release --out dist
          sccache: ${{ !startsWith(github.ref, 'refs/tags/') }}
      - name: Smoke test
        run: |
          python -m pip install dist/*.whl
          python -c "$SMOKE"
      - name: Upload wheels
        uses: actions/upload-artifact@v6
        with:
          name: wheels-macos-${{ matrix.platform.target }}
          path: dist

  sdist:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v6
      - name: Build sdist
        uses: PyO3/maturin-action@v1
        with:
          command: sdist
          args: --out dist
      - name: Upload sdist
        uses: actions/upload-artifact@v6
        with:
          name: wheels-sdist
          path: dist

  release:
    name: Publish to PyPI
    runs-on: ubuntu-latest
    if: ${{ startsWith(github.ref, 'refs/tags/') }}
    needs: [linux, windows, macos, sdist]
    environment: pypi
    permissions:
      # PyPI trusted publishing, and the artifacts' attestation
      id-token: write
      contents: write
      attestations: write
    steps:
      - uses: actions/download-artifact@v7
      - name: Generate artifact attestation
        uses: actions/attest@v4
        with:
          subject-path: 'wheels-*/*'
      - name: Install uv
        uses: astral-sh/setup-uv@v7
      - name: Publish to PyPI (trusted publishing)
        run: uv publish --trusted-publishing always 'wheels-*/*'
