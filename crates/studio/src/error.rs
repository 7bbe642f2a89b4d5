//! The studio's one error type, and the JSON error of the API.

use axum::Json;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde::Serialize;

/// Errors starting or running the studio.
#[derive(Debug, thiserror::Error)]
pub enum StudioError {
    /// The address could not be bound (in use, not local, no permission).
    #[error("{what} {addr}: cannot listen there ({reason}); choose another --port or --bind")]
    Bind {
        /// The flag that set it.
        what: &'static str,
        /// The address.
        addr: String,
        /// The system's reason.
        reason: String,
    },
    /// The server failed while running.
    #[error("the studio's server failed: {0}")]
    Serve(String),
    /// The scenario is invalid.
    #[error(transparent)]
    Scenario(#[from] scenario::ScenarioError),
    /// The tuned or despin loops could not be built on the scenario.
    #[error("the studio's loops: {0}")]
    Loops(String),
}

/// An API error: an HTTP status and `{"error": {"field": …, "message": …}}`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ApiError {
    #[serde(skip)]
    status: StatusCode,
    /// The request field at fault (`zeros[1]`, `loop`), if one is.
    pub field: Option<String>,
    /// What was expected, what was found and how to fix it.
    pub message: String,
}

impl ApiError {
    /// A 400 naming `field`.
    pub fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            status: StatusCode::BAD_REQUEST,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// An error with a status and no field.
    pub fn status(status: StatusCode, message: impl Into<String>) -> Self {
        Self {
            status,
            field: None,
            message: message.into(),
        }
    }

    /// An error with a status other than 400 naming `field` (a 404 for an unknown run id).
    pub fn status_field(
        status: StatusCode,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> Self {
        Self {
            status,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// The HTTP status.
    pub fn http_status(&self) -> StatusCode {
        self.status
    }
}

#[derive(Serialize)]
struct Body<'a> {
    error: &'a ApiError,
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, Json(Body { error: &self })).into_response()
    }
}

impl From<design::DesignError> for ApiError {
    fn from(e: design::DesignError) -> Self {
        use design::DesignError as E;
        match &e {
            E::InvalidArgument { what, .. } | E::UnpairedComplex { what, .. } => {
                Self::field(*what, e.to_string())
            }
            E::ImproperCompensator { .. } => Self::field("zeros", e.to_string()),
            _ => Self::status(StatusCode::UNPROCESSABLE_ENTITY, e.to_string()),
        }
    }
}

impl From<scenario::ScenarioError> for ApiError {
    fn from(e: scenario::ScenarioError) -> Self {
        Self::status(StatusCode::UNPROCESSABLE_ENTITY, e.to_string())
    }
}

impl From<sim::SimError> for ApiError {
    fn from(e: sim::SimError) -> Self {
        match &e {
            sim::SimError::InvalidOverride { field, .. } => Self::field(*field, e.to_string()),
            _ => Self::status(StatusCode::UNPROCESSABLE_ENTITY, e.to_string()),
        }
    }
}
