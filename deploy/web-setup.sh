#!/usr/bin/env bash
# The web page's front-end libraries: installs the npm packages pinned in package-lock.json
# (`npm ci`, only when the lock file changed since the last install) and copies the files
# the page loads into web/vendor/ (gitignored; served by `hevcal serve` like the rest of
# web/). Nothing is fetched at run time. Called by deploy/build.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

stamp=node_modules/.hevcal-package-lock.json
if ! cmp -s package-lock.json "$stamp"; then
  # Node trusts its own CA list; add the system's, so that a CA installed in
  # /usr/local/share/ca-certificates (a company's TLS proxy) is trusted too.
  if [[ -z ${NODE_EXTRA_CA_CERTS:-} && -r /etc/ssl/certs/ca-certificates.crt ]]; then
    export NODE_EXTRA_CA_CERTS=/etc/ssl/certs/ca-certificates.crt
  fi
  npm ci --no-audit --no-fund --loglevel=error >/dev/null
  cp package-lock.json "$stamp"
fi

vendor=web/vendor
mkdir -p "$vendor"
copy() {  # copy SOURCE TARGET-NAME, only when it differs (keeps the served set stable)
  cmp -s "$1" "$vendor/$2" || cp "$1" "$vendor/$2"
}
copy node_modules/uplot/dist/uPlot.esm.js uPlot.esm.js
copy node_modules/uplot/dist/uPlot.min.css uPlot.min.css
copy node_modules/uplot/LICENSE uPlot.LICENSE.txt
copy node_modules/plotly.js-dist-min/plotly.min.js plotly.min.js
copy node_modules/plotly.js-dist-min/LICENSE plotly.LICENSE.txt
