"""Predictors: each publishes `InterceptEstimate | NoEstimate` on an `intercept` port."""
