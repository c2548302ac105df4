# The page on GitHub Pages: `./build.sh site` builds the wasm module and writes the static site
# (dist/: content-hashed assets, preloads, precompressed copies), which is deployed as is.
# Enable it once under Settings -> Pages -> Source: "GitHub Actions". docs/deploy.md has other hosts.
name: pages

on:
  push:
    branches: [main]
  workflow_dispatch:

permissions:
  contents: read
  pages: write
  id-token: write

concurrency:
  group: pages
  cancel-in-progress: true

jobs:
  build:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-node@v4
        with:
          node-version: 20
      # wasm-bindgen-cli takes minutes to install and the fat-LTO module minutes to build:
      # keep both between runs.
      - uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/wasm-bindgen
            ~/.cargo/bin/wasm-bindgen-test-runner
            ~/.cargo/bin/wasm2es6js
            ~/.cargo/registry
            target
          key: site-${{ runner.os }}-${{ hashFiles('Cargo.lock', 'build.sh') }}
          restore-keys: site-${{ runner.os }}-
      - run: ./build.sh site
      - uses: actions/upload-pages-artifact@v3
        with:
          path: dist

  deploy:
    needs: build
    runs-on: ubuntu-latest
    environment:
      name: github-pages
      url: ${{ steps.deployment.outputs.page_url }}
    steps:
      - id: deployment
        uses: actions/deploy-pages@v4
