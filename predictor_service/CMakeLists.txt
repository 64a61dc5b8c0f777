# predictor_service: filled in by its issue.
