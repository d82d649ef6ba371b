"""What every stage runs inside: the stage registry, the run context, MLflow tracking and provenance."""
