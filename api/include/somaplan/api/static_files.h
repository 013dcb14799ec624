// The dashboard's static files: GET of a path under the dashboard directory.
//
// The request path is percent-decoded, split on '/', and refused (404) if any segment is "..",
// ".", empty-but-not-last, or holds a NUL or a backslash: nothing outside the directory is
// reachable, with or without symlinks inside it being followed (they are, as the operator put
// them there). "/" and directories serve their index.html. Content-Type by extension.
//
// Compression (issue 15): the dashboard build writes file.br and file.gz beside each large text
// asset (clients/dashboard/compress.mjs). When accept_encoding allows br (or else gzip) and the
// copy exists, its bytes are sent with Content-Encoding; every compressible answer says
// Vary: Accept-Encoding. Caching: files under assets/ (vite's content-hashed names) are
// immutable for a year; index.html is revalidated every time (it names the current assets);
// anything else may be kept an hour.
#pragma once

#include <string>

#include "somaplan/api/http.h"

namespace somaplan::api {

// nullopt-like: status 404 in the response when there is no such file. accept_encoding: the
// request's Accept-Encoding header ("" = identity only).
Response serve_static(const std::string& dir, const std::string& request_path,
                      const std::string& accept_encoding = "");

// Whether an Accept-Encoding header value accepts coding ("gzip", "br"): listed (or "*") and
// not with q=0.
bool accepts_encoding(const std::string& accept_encoding, const std::string& coding);

// "text/html; charset=utf-8" for ".html", ...; "application/octet-stream" when unknown.
std::string content_type_for(const std::string& path);

}  // namespace somaplan::api
