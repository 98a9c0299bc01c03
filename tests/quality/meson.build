# estimator quality tests
