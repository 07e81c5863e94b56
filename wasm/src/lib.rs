//! The sdpd core for the browser (filled by the browser-demo work).
