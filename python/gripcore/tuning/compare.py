"""placeholder"""
def compare_tuned(*a, **k): raise NotImplementedError
class CompareResult: pass
