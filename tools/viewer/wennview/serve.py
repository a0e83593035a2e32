"""`wenn_view.py serve`: the replay page (tools/viewer/web/) and run files over HTTP on
127.0.0.1, for a browser on the same machine. The page reads the files itself, with
h5wasm; this server only hands out bytes: the page's folder (with its node_modules,
where npm put h5wasm) and the run files named on the command line, nothing else."""
import http.server
import os
import re
import socketserver
import sys
import urllib.parse

WEB = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "web")
H5WASM = os.path.join(WEB, "node_modules", "h5wasm", "dist", "esm", "hdf5_hl.js")
TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
         ".mjs": "text/javascript; charset=utf-8", ".css": "text/css; charset=utf-8",
         ".png": "image/png", ".json": "application/json", ".h5": "application/x-hdf5"}


class ServeError(Exception):
    pass


def page_missing():
    """None when the page can be served, else what is missing, in one line."""
    if not os.path.isfile(os.path.join(WEB, "index.html")):
        return f"no replay page at {WEB}"
    if not os.path.isfile(H5WASM):
        return (f"h5wasm is not installed in {WEB}/node_modules: run `npm ci` there "
                "(setup.sh does)")
    return None


def make_handler(files):
    """files: {url name: path}. Served under /files/NAME."""

    class Handler(http.server.BaseHTTPRequestHandler):
        def log_message(self, fmt, *args):  # quiet: the terminal shows the URL only
            pass

        def do_GET(self):
            self.respond(body=True)

        def do_HEAD(self):
            self.respond(body=False)

        def resolve(self):
            path = urllib.parse.unquote(urllib.parse.urlsplit(self.path).path)
            if path.startswith("/files/"):
                return files.get(path[len("/files/"):])
            if path in ("", "/"):
                path = "/index.html"
            full = os.path.realpath(os.path.join(WEB, path.lstrip("/")))
            # Only what lies inside the page's folder: no ../ walks out of it.
            if full != WEB and not full.startswith(os.path.realpath(WEB) + os.sep):
                return None
            return full if os.path.isfile(full) else None

        def respond(self, body):
            full = self.resolve()
            if full is None:
                self.send_error(404, "not found")
                return
            try:
                f = open(full, "rb")
            except OSError:
                self.send_error(403, "cannot be read")
                return
            with f:
                size = os.fstat(f.fileno()).st_size
                # One byte range (`Range: bytes=A-B`, the page's reads far ahead of its
                # download of a run file), else the whole file.
                first, last = 0, size - 1
                asked = self.headers.get("Range")
                if asked:
                    m = re.fullmatch(r"bytes=(\d+)-(\d*)", asked.strip())
                    bad = not m or int(m.group(1)) >= size or (
                        m.group(2) != "" and int(m.group(2)) < int(m.group(1)))
                    if bad:
                        self.send_response(416)
                        self.send_header("Content-Range", f"bytes */{size}")
                        self.send_header("Content-Length", "0")
                        self.end_headers()
                        return
                    first = int(m.group(1))
                    last = min(size - 1, int(m.group(2))) if m.group(2) else size - 1
                self.send_response(206 if asked else 200)
                self.send_header("Content-Type", TYPES.get(os.path.splitext(full)[1].lower(),
                                                           "application/octet-stream"))
                self.send_header("Content-Length", str(last - first + 1))
                if asked:
                    self.send_header("Content-Range", f"bytes {first}-{last}/{size}")
                self.send_header("Accept-Ranges", "bytes")
                self.send_header("Cache-Control", "no-store")
                # Cross-origin isolation, so that the page may share memory with its
                # worker (a download the worker reads as it arrives); the page loads
                # nothing from elsewhere.
                self.send_header("Cross-Origin-Opener-Policy", "same-origin")
                self.send_header("Cross-Origin-Embedder-Policy", "require-corp")
                self.end_headers()
                if body:
                    try:
                        f.seek(first)
                        left = last - first + 1
                        while left > 0:
                            chunk = f.read(min(left, 1 << 20))
                            if not chunk:
                                break
                            self.wfile.write(chunk)
                            left -= len(chunk)
                    except (BrokenPipeError, ConnectionResetError):
                        pass

    return Handler


class Server(socketserver.ThreadingMixIn, http.server.HTTPServer):
    daemon_threads = True
    allow_reuse_address = True


def url_names(paths):
    """A name per file for its URL: its base name, numbered when two share one."""
    names = {}
    for i, p in enumerate(paths):
        name = os.path.basename(p)
        if name in names:
            name = f"{i + 1}-{name}"
        names[name] = os.path.abspath(p)
    return names


def serve(paths, port=0):
    missing = page_missing()
    if missing:
        raise ServeError(missing)
    files = url_names(paths)
    try:
        server = Server(("127.0.0.1", port), make_handler(files))
    except OSError as e:
        raise ServeError(f"cannot listen on 127.0.0.1:{port} ({e.strerror or e})")
    query = "&".join("file=" + urllib.parse.quote("/files/" + n) for n in files)
    url = f"http://127.0.0.1:{server.server_address[1]}/index.html" + (f"?{query}" if query else "")
    print(url, flush=True)  # the line a test (or a person) waits for
    print("serving the replay page; Ctrl-C stops", file=sys.stderr, flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
    return 0
