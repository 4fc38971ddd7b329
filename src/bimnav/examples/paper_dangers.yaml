# The paper's GPT-3.5-turbo danger levels (its 'Object Evaluation and Danger Coefficients'),
# keyed by the suite's Revit-style families. Use: bimnav demo --assessor manual --manual-file THIS
Basic Wall:Interior Partition:
  danger: 0.2
  reason: Static objects, easily navigated around. Low danger level.
Chair-Breuer:Chair-Breuer:
  danger: 0.5
  reason: Potential obstruction, moderate risk.
Mobile Robot:Other Robot:
  danger: 0.8
  reason: Dynamic object with unpredictable movements. Higher risk.
Concrete Floor Grinder:Grinder:
  danger: 0.9
  reason: High-risk due to cutting capabilities and potential for serious harm. Highest
    danger level.
