// GL error reporting shared by the runtime: a debug-output callback (debug builds) that records GL
// errors, and checkGl() which turns a recorded error, or glGetError(), into a city::Error.
#pragma once

namespace city {

// Enables synchronous debug output with a callback that records GL errors (debug builds only; in
// release builds it does nothing). Needs a current context.
void installGlDebugOutput();

// Throws city::Error(ExitCode::Runtime) "GL error during <what>: <message>" if the debug callback
// recorded an error or glGetError() reports one since the last call.
void checkGl(const char* what);

} // namespace city
