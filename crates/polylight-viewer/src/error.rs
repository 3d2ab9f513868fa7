//! [`ViewerError`]: why the viewer could not start or stopped, each a one-line message.

/// Why `polylight view` failed.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// No window system to open a window on.
    #[error("cannot open a window: no display ({0}); `polylight render` works headless")]
    NoDisplay(String),
    /// No GPU adapter (or software rasteriser) that can draw to the window.
    #[error(
        "cannot start the viewer: no GPU adapter ({0}); `polylight render` works headless (--backend cpu without one)"
    )]
    NoAdapter(String),
    /// Creating the window, the surface or the device failed.
    #[error("cannot start the viewer: {0}")]
    Start(String),
    /// A scripted step failed (the script stops the viewer).
    #[error("script: {0}")]
    Script(String),
}
