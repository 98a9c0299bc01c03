# tests for elements
